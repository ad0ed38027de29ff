#pragma once
// The output arrays every frame shares, block or particle (docs/design.md output conventions).
#include <vector>

#include "cdem/fem/material.hpp"
#include "cdem/fem/vtk_io.hpp"

namespace cdem {

// x - x0, as a 2-vector field named "displacement".
inline Field displacement_field(const std::vector<double>& x, const std::vector<double>& x0) {
  Field d{"displacement", 2, std::vector<double>(x.size())};
  for (std::size_t i = 0; i < x.size(); ++i) d.values[i] = x[i] - x0[i];
  return d;
}

// Appends sxx, syy, sxy, szz and mean_stress of a list of stresses.
inline void append_stress_fields(std::vector<Field>& out, const std::vector<Stress>& s) {
  Field xx{"sxx", 1, {}}, yy{"syy", 1, {}}, xy{"sxy", 1, {}}, zz{"szz", 1, {}}, mean{"mean_stress", 1, {}};
  for (const Stress& t : s) {
    xx.values.push_back(t.xx);
    yy.values.push_back(t.yy);
    xy.values.push_back(t.xy);
    zz.values.push_back(t.zz);
    mean.values.push_back((t.xx + t.yy + t.zz) / 3);
  }
  for (Field* f : {&xx, &yy, &xy, &zz, &mean}) out.push_back(std::move(*f));
}

}  // namespace cdem
