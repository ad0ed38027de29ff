#!/usr/bin/python3
"""Validate scene files against the scene JSON Schema (docs/scene.schema.json).

Usage:
    /usr/bin/python3 scripts/validate_scenes.py [--schema FILE] [--mutate] SCENE.json...

Scene files may hold // and /* */ comments, which the scene reader skips (nlohmann::json's
ignore_comments); they are stripped here the same way (outside strings) before validating.

--mutate  the schema's own test: for each scene, and for every JSON object in it, a copy with an
          unknown key "zz_typo": {} added to that object must fail validation (a closed object
          rejects the key; a map of names, such as "materials", gets an entry that lacks its
          required keys). Reports any copy that passes, and how many copies were checked.

Exit status: 0 when every scene is valid (with --mutate: and every copy invalid); 1 otherwise;
2 on bad usage or a missing module (python3-jsonschema).
"""

import argparse
import copy
import json
import os
import sys

try:
    import jsonschema
except ImportError:
    sys.exit("validate_scenes.py: error: no `jsonschema` module (Debian package python3-jsonschema)")

PROG = "validate_scenes.py"


def strip_comments(text):
    """The text with // line and /* */ block comments outside strings replaced by spaces (so
    that line numbers in JSON errors stay right)."""
    out, i, n = [], 0, len(text)
    in_string = False
    while i < n:
        c = text[i]
        if in_string:
            out.append(c)
            if c == "\\" and i + 1 < n:
                out.append(text[i + 1])
                i += 1
            elif c == '"':
                in_string = False
            i += 1
        elif c == '"':
            in_string = True
            out.append(c)
            i += 1
        elif text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            if j < 0:
                raise ValueError("unterminated /* comment")
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j + 2]))
            i = j + 2
        else:
            out.append(c)
            i += 1
    return "".join(out)


def load_scene(path):
    with open(path, encoding="utf-8") as f:
        return json.loads(strip_comments(f.read()))


def where(error):
    return "/".join(str(p) for p in error.absolute_path) or "(root)"


def objects(node, path=()):
    """The paths of every JSON object in `node`, the root first."""
    if isinstance(node, dict):
        yield path
        for k, v in node.items():
            yield from objects(v, path + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from objects(v, path + (i,))


def at(node, path):
    for p in path:
        node = node[p]
    return node


def main(argv=None):
    ap = argparse.ArgumentParser(prog=PROG, description="Validate scene files against the scene JSON Schema.")
    ap.add_argument("scenes", nargs="+", help="scene files (.json, comments allowed)")
    ap.add_argument("--schema", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs",
                                                     "scene.schema.json"))
    ap.add_argument("--mutate", action="store_true",
                    help="check that an unknown key in any object of each scene fails validation")
    args = ap.parse_args(argv)

    with open(args.schema, encoding="utf-8") as f:
        schema = json.load(f)
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    validator = cls(schema)

    failed = 0
    for path in args.scenes:
        try:
            scene = load_scene(path)
        except (OSError, ValueError) as e:
            print(f"{path}: cannot read: {e}")
            failed += 1
            continue
        errors = sorted(validator.iter_errors(scene), key=lambda e: list(e.absolute_path))
        if errors:
            failed += 1
            for e in errors:
                print(f"{path}: {where(e)}: {e.message}")
            continue
        if not args.mutate:
            print(f"{path}: valid")
            continue
        copies, passed = 0, []
        for p in objects(scene):
            mutated = copy.deepcopy(scene)
            at(mutated, p)["zz_typo"] = {}
            copies += 1
            if validator.is_valid(mutated):
                passed.append("/".join(str(k) for k in p) or "(root)")
        if passed:
            failed += 1
            for p in passed:
                print(f"{path}: an unknown key 'zz_typo' in {p} passes validation")
        else:
            print(f"{path}: valid; all {copies} copies with an unknown key rejected")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
