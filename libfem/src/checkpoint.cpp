#include "cdem/fem/checkpoint.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cdem/fem/errors.hpp"

namespace cdem {

namespace {

// FNV-1a, 64 bits: the checksum of the datasets and the scene's hash. Not cryptographic: it
// catches a damaged or truncated file, not a forged one.
struct Fnv {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ull;
  }
};

std::uint64_t checksum(const std::map<std::string, CheckpointBlob>& blobs) {
  Fnv f;
  for (const auto& [name, b] : blobs) {  // in name order, the order a reader sees them in too
    f.add(name.data(), name.size() + 1);
    f.add(&b.kind, 1);
    const std::uint64_t n = b.bytes.size();
    f.add(&n, sizeof n);
    f.add(b.bytes.data(), b.bytes.size());
  }
  return f.h;
}

std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string scene_hash(const std::string& scene) {
  Fnv f;
  f.add(scene.data(), scene.size());
  return hex(f.h);
}

hid_t h5_type(CheckpointKind k) {
  switch (k) {
    case CheckpointKind::f64: return H5T_NATIVE_DOUBLE;
    case CheckpointKind::i32: return H5T_NATIVE_INT32;
    case CheckpointKind::i64: return H5T_NATIVE_INT64;
    case CheckpointKind::u8: return H5T_NATIVE_UINT8;
  }
  return H5T_NATIVE_UINT8;
}

std::size_t kind_size(CheckpointKind k) {
  return k == CheckpointKind::u8 ? 1 : k == CheckpointKind::i32 ? 4 : 8;
}

// An HDF5 handle closed when it goes out of scope.
struct H5 {
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5() {
    if (id >= 0) close(id);
  }
};

void write_attribute(hid_t at, const char* name, hid_t type, const void* value) {
  H5 space{H5Screate(H5S_SCALAR), H5Sclose};
  H5 a{H5Acreate2(at, name, type, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (a.id < 0 || H5Awrite(a.id, type, value) < 0) throw InputError(std::string("cannot write the attribute ") + name);
}

bool read_attribute(hid_t at, const char* name, hid_t type, void* value) {
  if (H5Aexists(at, name) <= 0) return false;
  H5 a{H5Aopen(at, name, H5P_DEFAULT), H5Aclose};
  return a.id >= 0 && H5Aread(a.id, type, value) >= 0;
}

void write_dataset(hid_t file, hid_t lcpl, const std::string& name, const CheckpointBlob& b) {
  const hsize_t n = b.bytes.size() / kind_size(b.kind);
  H5 space{H5Screate_simple(1, &n, nullptr), H5Sclose};
  H5 d{H5Dcreate2(file, name.c_str(), h5_type(b.kind), space.id, lcpl, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
  const unsigned char none = 0;
  if (d.id < 0 || H5Dwrite(d.id, h5_type(b.kind), H5S_ALL, H5S_ALL, H5P_DEFAULT, n ? b.bytes.data() : &none) < 0)
    throw InputError("cannot write the checkpoint dataset '" + name + "'");
}

CheckpointBlob read_dataset(hid_t file, const std::string& path, const std::string& name, CheckpointKind kind) {
  H5 d{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0) throw InputError("checkpoint '" + path + "': the dataset '" + name + "' is missing");
  H5 space{H5Dget_space(d.id), H5Sclose};
  const hssize_t n = H5Sget_simple_extent_npoints(space.id);
  CheckpointBlob b;
  b.kind = kind;
  b.bytes.resize(static_cast<std::size_t>(n) * kind_size(kind));
  unsigned char none = 0;
  if (n < 0 || H5Dread(d.id, h5_type(kind), H5S_ALL, H5S_ALL, H5P_DEFAULT, n ? b.bytes.data() : &none) < 0)
    throw InputError("checkpoint '" + path + "': cannot read the dataset '" + name + "'");
  return b;
}

void fsync_path(const std::string& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0 || ::fsync(fd) != 0) {
    if (fd >= 0) ::close(fd);
    throw InputError("cannot flush '" + path + "' to the disk");
  }
  ::close(fd);
}

// The names of the datasets, NUL-terminated one after another: the file's table of contents.
const char* const kIndex = "index";

}  // namespace

void CheckpointWriter::put(const std::string& name, CheckpointKind kind, const void* data, std::size_t bytes) {
  const std::string path = prefix_ + name;
  // A name is a dataset or a folder of them, never both (HDF5's groups).
  for (std::size_t at = path.find('/'); at != std::string::npos; at = path.find('/', at + 1))
    if (blobs_.count(path.substr(0, at))) throw std::logic_error("checkpoint field '" + path.substr(0, at) + "' is also a folder");
  const auto next = blobs_.lower_bound(path + "/");
  if (next != blobs_.end() && next->first.compare(0, path.size() + 1, path + "/") == 0)
    throw std::logic_error("checkpoint field '" + path + "' is also a folder");
  if (path == kIndex || path == "scene" || !blobs_.emplace(path, CheckpointBlob{kind, {}}).second)
    throw std::logic_error("checkpoint field '" + path + "' given twice");
  auto& b = blobs_[path].bytes;
  b.resize(bytes);
  if (bytes) std::memcpy(b.data(), data, bytes);
}

void CheckpointWriter::operator()(const std::string& name, const std::string& s) {
  put(name, CheckpointKind::u8, s.data(), s.size());
}

void CheckpointWriter::operator()(const std::string& name, const std::vector<std::string>& v) {
  std::string all;
  for (const std::string& s : v) all += s, all += '\0';
  (*this)(name, all);
}

void CheckpointWriter::write(const std::string& path) const {
  const std::string tmp = path + ".part";
  {
    H5E_auto2_t func;
    void* data;
    H5Eget_auto2(H5E_DEFAULT, &func, &data);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors become exceptions, not prints
    H5 file{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    H5Eset_auto2(H5E_DEFAULT, func, data);
    if (file.id < 0) throw InputError("cannot create the checkpoint '" + tmp + "'");
    H5 lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
    H5Pset_create_intermediate_group(lcpl.id, 1);
    std::string index;
    for (const auto& [name, b] : blobs_) {
      write_dataset(file.id, lcpl.id, name, b);
      index += name, index += '\0';
    }
    write_dataset(file.id, lcpl.id, kIndex, {CheckpointKind::u8, {index.begin(), index.end()}});
    const int version = kCheckpointFormat;
    const std::uint64_t sum = checksum(blobs_);
    const std::int64_t step = step_;
    write_attribute(file.id, "format_version", H5T_NATIVE_INT, &version);
    write_attribute(file.id, "checksum", H5T_NATIVE_UINT64, &sum);
    write_attribute(file.id, "step", H5T_NATIVE_INT64, &step);
    write_attribute(file.id, "t", H5T_NATIVE_DOUBLE, &t_);
    // The scene as a dataset (it can exceed an attribute's 64 KiB), its hash as an attribute.
    write_dataset(file.id, lcpl.id, "scene", {CheckpointKind::u8, {scene_.begin(), scene_.end()}});
    const std::string h = scene_hash(scene_);
    H5 str{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(str.id, h.size() + 1);
    write_attribute(file.id, "scene_hash", str.id, h.c_str());
    if (H5Fflush(file.id, H5F_SCOPE_GLOBAL) < 0) throw InputError("cannot write the checkpoint '" + tmp + "'");
  }
  fsync_path(tmp, O_RDONLY);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw InputError("cannot rename '" + tmp + "' to '" + path + "'");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  fsync_path(dir.empty() ? "." : dir, O_RDONLY | O_DIRECTORY);  // the rename itself
}

CheckpointReader::CheckpointReader(const std::string& path) : path_(path) {
  const std::string what = "checkpoint '" + path + "'";
  if (!std::filesystem::is_regular_file(path)) throw InputError(what + " does not exist");
  H5E_auto2_t func;
  void* data;
  H5Eget_auto2(H5E_DEFAULT, &func, &data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  struct Restore {
    H5E_auto2_t f;
    void* d;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, f, d); }
  } restore{func, data};
  H5 file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) throw InputError(what + " is not an HDF5 file (or is truncated)");
  int version = -1;
  if (!read_attribute(file.id, "format_version", H5T_NATIVE_INT, &version))
    throw InputError(what + " has no format_version: it is not a checkpoint");
  if (version != kCheckpointFormat)
    throw InputError(what + " is of format version " + std::to_string(version) + "; this build reads version " +
                     std::to_string(kCheckpointFormat));
  std::uint64_t sum = 0;
  std::int64_t step = 0;
  if (!read_attribute(file.id, "checksum", H5T_NATIVE_UINT64, &sum) ||
      !read_attribute(file.id, "step", H5T_NATIVE_INT64, &step) || !read_attribute(file.id, "t", H5T_NATIVE_DOUBLE, &t_))
    throw InputError(what + " lacks its checksum, step or t");
  step_ = step;
  const CheckpointBlob index = read_dataset(file.id, path, kIndex, CheckpointKind::u8);
  const CheckpointBlob scene = read_dataset(file.id, path, "scene", CheckpointKind::u8);
  scene_.assign(scene.bytes.begin(), scene.bytes.end());
  std::vector<std::pair<std::string, CheckpointKind>> names;
  for (std::size_t at = 0; at < index.bytes.size();) {
    std::string name(reinterpret_cast<const char*>(index.bytes.data() + at));
    at += name.size() + 1;
    H5 d{H5Dopen2(file.id, name.c_str(), H5P_DEFAULT), H5Dclose};
    if (d.id < 0) throw InputError(what + ": the dataset '" + name + "' is missing");
    H5 type{H5Dget_type(d.id), H5Tclose};
    CheckpointKind k = CheckpointKind::u8;
    for (CheckpointKind c : {CheckpointKind::f64, CheckpointKind::i32, CheckpointKind::i64, CheckpointKind::u8})
      if (H5Tequal(type.id, h5_type(c)) > 0) k = c;
    names.emplace_back(name, k);
  }
  for (const auto& [name, k] : names) blobs_[name] = read_dataset(file.id, path, name, k);
  if (checksum(blobs_) != sum)
    throw InputError(what + ": the checksum of its datasets does not match (" + hex(checksum(blobs_)) + ", stored " +
                     hex(sum) + "): the file is damaged");
}

void CheckpointReader::check_scene(const nlohmann::json& scene) const {
  if (scene_hash(scene.dump()) == scene_hash(scene_)) return;
  const nlohmann::json saved = nlohmann::json::parse(scene_, nullptr, false);
  std::ostringstream os;
  os << "checkpoint '" << path_ << "' is of another scene:";
  int shown = 0;
  if (saved.is_discarded()) {
    os << " its scene record is not JSON";
  } else {
    for (const auto& op : nlohmann::json::diff(saved, scene)) {
      if (shown++ == 5) {
        os << " ...";
        break;
      }
      const nlohmann::json::json_pointer at(op["path"].get<std::string>());
      os << " " << op["path"].get<std::string>() << " is "
         << (saved.contains(at) ? saved[at].dump() : std::string("absent")) << " in the checkpoint and "
         << (scene.contains(at) ? scene[at].dump() : std::string("absent")) << " here;";
    }
  }
  throw InputError(os.str());
}

const CheckpointBlob& CheckpointReader::get(const std::string& name, CheckpointKind kind) const {
  const auto it = blobs_.find(prefix_ + name);
  if (it == blobs_.end())
    throw InputError("checkpoint '" + path_ + "' has no dataset '" + prefix_ + name +
                     "': it was written by a run with other solvers");
  if (it->second.kind != kind) mismatch(name, "another element type");
  return it->second;
}

void CheckpointReader::mismatch(const std::string& name, const std::string& expected) const {
  throw InputError("checkpoint '" + path_ + "': the dataset '" + prefix_ + name + "' does not hold " + expected);
}

void CheckpointReader::operator()(const std::string& name, std::string& s) {
  const CheckpointBlob& b = get(name, CheckpointKind::u8);
  s.assign(b.bytes.begin(), b.bytes.end());
}

void CheckpointReader::operator()(const std::string& name, std::vector<std::string>& v) {
  std::string all;
  (*this)(name, all);
  v.clear();
  for (std::size_t at = 0; at < all.size();) {
    const std::size_t end = all.find('\0', at);
    if (end == std::string::npos) mismatch(name, "NUL-terminated strings");
    v.push_back(all.substr(at, end - at));
    at = end + 1;
  }
}

nlohmann::json scene_identity(nlohmann::json resolved) {
  if (resolved.contains("time"))
    for (const char* k : {"safety", "energy_guard"}) resolved["time"].erase(k);
  if (resolved.contains("run")) resolved["run"].erase("threads");
  return resolved;
}

}  // namespace cdem
