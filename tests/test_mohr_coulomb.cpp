// Tests of the Mohr-Coulomb + tension cutoff return (docs/method.md 6).
//
// Most region tests run "backwards": pick the returned stress sigma on the target face / edge / corner,
// pick positive multipliers lambda, and build the trial as sigma + sum lambda D m. The return must then
// give back exactly sigma, the region, and dep = sum lambda m. Knowing the answer makes the checks
// independent of the implementation's own linear algebra.
//
// Tolerance convention: "relative" means relative to the stress scale max(|s_trial|, C, T, 1) used by
// the code. The return is a <= 3x3 solve plus a few sums, so its round-off is ~1e-15 of that scale;
// 1e-10 is loose enough to never flake on round-off and tight enough to catch any real error (a wrong
// active set or a missing Lame term moves stresses by >= 1e-4 of the scale here).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "cdem/fem/material.hpp"
#include "cdem/fem/mohr_coulomb.hpp"

using namespace cdem;

namespace {

using V3 = std::array<double, 3>;

constexpr double kC = 3e6, kT = 1e6, kE = 30e9, kNu = 0.25;
constexpr double kRel = 1e-10;

Material make_material(double phi_deg, double psi_deg, double T = kT) {
  Material m;
  m.name = "rock";
  m.model = MaterialModel::mohr_coulomb;
  m.rho = 2500;
  m.K = bulk_modulus(kE, kNu);
  m.G = shear_modulus(kE, kNu);
  m.C = kC;
  m.T = T;
  m.phi_deg = phi_deg;
  m.psi_deg = psi_deg;
  m.finalize();
  return m;
}

// Independent restatement of the model (from the brief, not from the implementation).
double t_eff(const Material& m) { return m.sin_phi > 0 ? std::min(m.T, m.C * m.cos_phi / m.sin_phi) : m.T; }
double f_mc(const Material& m, double si, double sj) {
  return (si - sj) + (si + sj) * m.sin_phi - 2 * m.C * m.cos_phi;
}
// All nine yield functions: f_ij for the six ordered pairs, then s_i - T_eff.
std::vector<double> yields(const Material& m, const V3& s) {
  std::vector<double> f;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) f.push_back(f_mc(m, s[i], s[j]));
  for (int i = 0; i < 3; ++i) f.push_back(s[i] - t_eff(m));
  return f;
}
double max_yield(const Material& m, const V3& s) {
  double f = -1e300;
  for (double v : yields(m, s)) f = std::max(f, v);
  return f;
}
V3 D_times(const Material& m, const V3& v) {
  const double lame = m.K - 2 * m.G / 3, tr = v[0] + v[1] + v[2];
  return {lame * tr + 2 * m.G * v[0], lame * tr + 2 * m.G * v[1], lame * tr + 2 * m.G * v[2]};
}
// D^{-1}: volumetric 1/(9K) 1 1^T plus deviatoric 1/(2G) (I - 1 1^T / 3).
V3 Dinv_times(const Material& m, const V3& v) {
  const double tr = v[0] + v[1] + v[2];
  V3 r;
  for (int i = 0; i < 3; ++i) r[i] = tr / (9 * m.K) + (v[i] - tr / 3) / (2 * m.G);
  return r;
}
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const V3& a) { return std::sqrt(dot(a, a)); }
double scale_of(const Material& m, const V3& s) {
  return std::max({std::abs(s[0]), std::abs(s[1]), std::abs(s[2]), m.C, m.T, 1.0});
}

// Flow directions in the sorted frame (s1 >= s2 >= s3): shear (i, j) uses psi; tension e_i.
V3 m_shear(const Material& m, int i, int j) {
  V3 v{0, 0, 0};
  v[i] = 1 + m.sin_psi;
  v[j] = -1 + m.sin_psi;
  return v;
}
V3 m_tension(int i) {
  V3 v{0, 0, 0};
  v[i] = 1;
  return v;
}
// Points on the MC plane f_13 = 0 (valid for phi = 0 too: no division by sin phi).
double mc_s1(const Material& m, double s3) {
  return (2 * m.C * m.cos_phi + s3 * (1 - m.sin_phi)) / (1 + m.sin_phi);
}
double mc_s3(const Material& m, double s1) {
  return (s1 * (1 + m.sin_phi) - 2 * m.C * m.cos_phi) / (1 - m.sin_phi);
}

struct Target {
  std::string name;
  V3 sigma;                  // returned stress, sorted
  std::vector<V3> flows;     // flow directions of the active planes
  std::vector<int> active;   // indices into yields() that must be 0 at sigma
  YieldRegion region;
};

// yields() indices: f_12=0, f_13=1, f_21=2, f_23=3, f_31=4, f_32=5, t1=6, t2=7, t3=8.
std::vector<Target> targets(const Material& m) {
  const double T = t_eff(m);
  const double s3 = -20e6, s1 = mc_s1(m, s3), s3c = mc_s3(m, T);
  return {
      {"shear", {s1, 0.5 * (s1 + s3), s3}, {m_shear(m, 0, 2)}, {1}, YieldRegion::shear},
      // s1 = s2: triaxial compression edge, f_13 and f_23.
      {"edge_s1_eq_s2", {s1, s1, s3}, {m_shear(m, 0, 2), m_shear(m, 1, 2)}, {1, 3}, YieldRegion::shear_edge},
      // s2 = s3: triaxial extension edge, f_13 and f_12.
      {"edge_s2_eq_s3", {s1, s3, s3}, {m_shear(m, 0, 2), m_shear(m, 0, 1)}, {1, 0}, YieldRegion::shear_edge},
      {"tension", {T, -0.5e6, -2e6}, {m_tension(0)}, {6}, YieldRegion::tension},
      {"corner_shear_tension", {T, 0.5 * (T + s3c), s3c}, {m_shear(m, 0, 2), m_tension(0)}, {1, 6},
       YieldRegion::corner},
      {"corner_two_tension", {T, T, -2e6}, {m_tension(0), m_tension(1)}, {6, 7}, YieldRegion::corner},
      {"corner_shear_two_tension", {T, T, s3c}, {m_shear(m, 0, 2), m_tension(0), m_tension(1)}, {1, 6, 7},
       YieldRegion::corner},
      {"apex", {T, T, T}, {m_tension(0), m_tension(1), m_tension(2)}, {6, 7, 8}, YieldRegion::apex},
  };
}

struct MatCase {
  const char* name;
  double phi, psi;
};
const MatCase kMaterials[] = {{"phi40_psi0", 40, 0}, {"phi40_psi40", 40, 40}, {"phi0_psi0", 0, 0}};

// Variational inequality of the energy-norm projection onto a convex set: sigma is the closest
// admissible point to trial in the D^{-1} norm iff (trial - sigma)^T D^{-1} (tau - sigma) <= 0 for every
// admissible tau. Checked against random admissible tau near sigma (local optimality, the hard part)
// and far from it. Tolerance: the product's round-off is ~1e-16 of |Dinv(trial - sigma)| |tau - sigma|
// times the round-off in sigma (~1e-15 relative); 1e-10 of (|w| |tau - sigma| + |w| scale) is ample.
void expect_closest_point(const Material& m, const V3& trial, const V3& sigma, std::mt19937_64& rng) {
  const V3 w = Dinv_times(m, {trial[0] - sigma[0], trial[1] - sigma[1], trial[2] - sigma[2]});
  const double sc = scale_of(m, trial);
  std::uniform_real_distribution<double> u(-1, 1);
  int tested = 0;
  for (int k = 0; k < 4000; ++k) {
    const double radius = (k % 2 == 0) ? 1e5 : 3e7;  // near and far
    const V3 tau{sigma[0] + radius * u(rng), sigma[1] + radius * u(rng), sigma[2] + radius * u(rng)};
    if (max_yield(m, tau) > 0) continue;
    ++tested;
    const V3 d{tau[0] - sigma[0], tau[1] - sigma[1], tau[2] - sigma[2]};
    ASSERT_LE(dot(w, d), kRel * norm(w) * (norm(d) + sc)) << "tau " << tau[0] << " " << tau[1] << " " << tau[2];
  }
  EXPECT_GT(tested, 100);  // the check must actually have sampled admissible points
}

}  // namespace

// An admissible stress comes back bit-for-bit unchanged, with zero dep (principal) and untouched
// dgamma_p (tensor): exact comparison because the elastic path must not touch its input at all.
TEST(MohrCoulomb, ElasticUnchanged) {
  for (const MatCase& mc : kMaterials) {
    const Material m = make_material(mc.phi, mc.psi);
    const double tr[][3] = {{0, 0, 0}, {-1e6, -2e6, -3e6}, {0.5e6, -1e6, -2e6}, {-10e6, -10e6, -10e6}};
    for (const auto& t : tr) {
      double s[3] = {t[0], t[1], t[2]}, dep[3] = {9, 9, 9};
      EXPECT_EQ(mohr_coulomb_return_principal(s, m, dep), YieldRegion::elastic) << mc.name;
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(s[i], t[i]);
        EXPECT_EQ(dep[i], 0.0);
      }
    }
    Stress st{-2e6, -3e6, 0.4e6, -1.5e6};
    const Stress st0 = st;
    double dg = 0;
    EXPECT_EQ(mohr_coulomb_return(st, m, &dg), YieldRegion::elastic);
    EXPECT_EQ(st.xx, st0.xx);
    EXPECT_EQ(st.yy, st0.yy);
    EXPECT_EQ(st.xy, st0.xy);
    EXPECT_EQ(st.zz, st0.zz);
    EXPECT_EQ(dg, 0.0);
  }
}

// Every region, for phi = 40 with psi = 0 and psi = 40, and for phi = 0 (Tresca + cutoff). The trial is
// built from the known answer (see top) and fed in every input order (the code must sort and unsort).
TEST(MohrCoulomb, EachRegionReturnsTheKnownAnswer) {
  std::mt19937_64 rng(12345);
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const MatCase& mc : kMaterials) {
    const Material m = make_material(mc.phi, mc.psi);
    for (const Target& tg : targets(m)) {
      SCOPED_TRACE(std::string(mc.name) + " " + tg.name);
      // The target must be admissible with exactly its planes active (else the test is wrong).
      const std::vector<double> f0 = yields(m, tg.sigma);
      ASSERT_LE(max_yield(m, tg.sigma), 1e-9 * kC);
      // Multipliers of different sizes so the planes are not symmetric by accident.
      const double lam[3] = {1.0e-4, 0.7e-4, 0.4e-4};
      V3 trial = tg.sigma, dep_expected{0, 0, 0};
      for (size_t a = 0; a < tg.flows.size(); ++a) {
        const V3 Dm = D_times(m, tg.flows[a]);
        for (int i = 0; i < 3; ++i) {
          trial[i] += lam[a] * Dm[i];
          dep_expected[i] += lam[a] * tg.flows[a][i];
        }
      }
      const double sc = scale_of(m, trial);
      for (const auto& p : perms) {
        double s[3], dep[3];
        for (int i = 0; i < 3; ++i) s[i] = trial[p[i]];
        const YieldRegion reg = mohr_coulomb_return_principal(s, m, dep);
        EXPECT_EQ(reg, tg.region);
        V3 sig, de;
        for (int i = 0; i < 3; ++i) {
          sig[p[i]] = s[i];
          de[p[i]] = dep[i];
        }
        for (int i = 0; i < 3; ++i) {
          EXPECT_NEAR(sig[i], tg.sigma[i], kRel * sc);
          // dep = sum lambda m with the chosen positive lambdas. Relative to |dep| (a strain, ~1e-4).
          EXPECT_NEAR(de[i], dep_expected[i], kRel * norm(dep_expected));
        }
        // Active yield functions vanish, all nine are satisfied.
        const std::vector<double> f = yields(m, sig);
        for (int a : tg.active) EXPECT_NEAR(f[a], 0.0, kRel * sc);
        for (double v : f) EXPECT_LE(v, kRel * sc);
        // Consistency: s_trial - s_returned == D dep (the correction is the whole vector lambda D m,
        // including the intermediate stress: the "unmapped s2" pitfall of docs/method.md 6).
        const V3 Dde = D_times(m, de);
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(trial[i] - sig[i], Dde[i], kRel * sc);
      }
      if (mc.phi == mc.psi) expect_closest_point(m, trial, tg.sigma, rng);
    }
  }
}

// The tension return must move the intermediate and minor stresses by the Lame term (docs/method.md 6
// pitfall "unmapped intermediate stress"): s2 and s3 drop by (K - 2G/3) lambda, not zero.
TEST(MohrCoulomb, TensionReturnMapsIntermediateStress) {
  const Material m = make_material(40, 0);
  double s[3] = {3e6, -0.5e6, -2e6}, dep[3];
  EXPECT_EQ(mohr_coulomb_return_principal(s, m, dep), YieldRegion::tension);
  const double lame = m.K - 2 * m.G / 3;
  const double lam = (3e6 - kT) / (lame + 2 * m.G);
  EXPECT_NEAR(s[0], kT, kRel * 3e6);
  EXPECT_NEAR(s[1], -0.5e6 - lame * lam, kRel * 3e6);
  EXPECT_NEAR(s[2], -2e6 - lame * lam, kRel * 3e6);
  EXPECT_LT(s[1], -0.5e6 - 1e5);  // really moved
  EXPECT_NEAR(dep[0], lam, kRel * lam);
  EXPECT_EQ(dep[1], 0.0);
  EXPECT_EQ(dep[2], 0.0);
}

// phi = 0 (Tresca with tension cutoff), psi = 0: the return is along 2G (1, 0, -1), so from
// (0, -10, -20) MPa it lands on s1 - s3 = 2C = 6 MPa at (-7, -10, -13) MPa. 1e-10 relative to the
// 20 MPa scale: see top.
TEST(MohrCoulomb, PhiZeroShearGivesTwoC) {
  const Material m = make_material(0, 0);
  double s[3] = {-20e6, 0, -10e6}, dep[3];  // scrambled order on purpose
  EXPECT_EQ(mohr_coulomb_return_principal(s, m, dep), YieldRegion::shear);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isfinite(s[i]));
    EXPECT_TRUE(std::isfinite(dep[i]));
  }
  EXPECT_NEAR(s[1] - s[0], 2 * kC, kRel * 20e6);
  EXPECT_NEAR(s[1], -7e6, kRel * 20e6);
  EXPECT_NEAR(s[2], -10e6, kRel * 20e6);
  EXPECT_NEAR(s[0], -13e6, kRel * 20e6);
  // Hydrostatic tension with phi = 0: no MC apex, the cutoff T itself is the apex.
  double h[3] = {5e6, 5e6, 5e6};
  EXPECT_EQ(mohr_coulomb_return_principal(h, m, dep), YieldRegion::apex);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(h[i], kT, kRel * 5e6);
}

// With T above C cot(phi) the MC apex caps the cutoff (FLAC): hydrostatic tension returns to
// C cot(phi) = 3.575 MPa for C = 3 MPa, phi = 40.
TEST(MohrCoulomb, TensionCutoffCappedByMcApex) {
  const Material m = make_material(40, 0, 10e6);
  const double apex = kC * m.cos_phi / m.sin_phi;
  double s[3] = {20e6, 20e6, 20e6}, dep[3];
  EXPECT_EQ(mohr_coulomb_return_principal(s, m, dep), YieldRegion::apex);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s[i], apex, kRel * 20e6);
  double u[3] = {20e6, 0, 0};
  mohr_coulomb_return_principal(u, m, dep);
  EXPECT_LE(max_yield(m, {u[0], u[1], u[2]}), kRel * 20e6);
  EXPECT_LE(u[0], apex * (1 + kRel));
}

// docs/method.md 6 pitfall "round-off choosing the sector": trials exactly on an edge and one or a few ulps
// off it (either side, any order) must give the same result to round-off. Tolerance 1e-10 relative:
// an ulp change in the trial may change the result only by a few ulps.
TEST(MohrCoulomb, SectorRoundoffIsHarmless) {
  for (const MatCase& mc : kMaterials) {
    const Material m = make_material(mc.phi, mc.psi);
    const V3 bases[] = {{-5e6, -5e6, -30e6}, {-2e6, -30e6, -30e6}, {3e6, 3e6, -4e6}, {4e6, 4e6, 4e6}};
    for (const V3& b : bases) {
      double ref[3] = {b[0], b[1], b[2]}, dep[3];
      mohr_coulomb_return_principal(ref, m, dep);
      const double sc = scale_of(m, b);
      for (int k = -3; k <= 3; ++k) {
        for (int which = 0; which < 3; ++which) {
          double s[3] = {b[0], b[1], b[2]};
          for (int r = 0; r < std::abs(k); ++r)
            s[which] = std::nextafter(s[which], k > 0 ? 1e300 : -1e300);
          double rev[3] = {s[2], s[1], s[0]};
          mohr_coulomb_return_principal(s, m, dep);
          mohr_coulomb_return_principal(rev, m, dep);
          for (int i = 0; i < 3; ++i) {
            ASSERT_TRUE(std::isfinite(s[i]));
            EXPECT_NEAR(s[i], ref[i], kRel * sc) << mc.name;
            EXPECT_NEAR(rev[2 - i], ref[i], kRel * sc) << mc.name;
          }
        }
      }
    }
  }
}

// Many random trials, including exact and near ties and huge magnitudes: never throws, always
// admissible, consistent (trial - sigma = D dep), and idempotent. For psi = phi, also the closest point.
TEST(MohrCoulomb, RandomTrialsAreAdmissibleAndConsistent) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u(-1, 1);
  const Material mats[] = {make_material(40, 0), make_material(40, 40), make_material(0, 0),
                           make_material(40, 20, 10e6), make_material(25, 25, 0)};
  for (const Material& m : mats) {
    for (int k = 0; k < 3000; ++k) {
      const double mag = (k % 10 == 0) ? 1e12 : 40e6;
      V3 t{mag * u(rng), mag * u(rng), mag * u(rng)};
      if (k % 7 == 1) t[1] = t[0];                              // exact ties
      if (k % 7 == 2) t[2] = t[1];
      if (k % 7 == 3) t[2] = t[1] = t[0];
      if (k % 7 == 4) t[1] = t[0] * (1 + 1e-15);                // near ties
      double s[3] = {t[0], t[1], t[2]}, dep[3];
      ASSERT_NO_THROW(mohr_coulomb_return_principal(s, m, dep)) << t[0] << " " << t[1] << " " << t[2];
      const V3 sig{s[0], s[1], s[2]}, de{dep[0], dep[1], dep[2]};
      const double sc = scale_of(m, t);
      ASSERT_LE(max_yield(m, sig), kRel * sc);
      const V3 Dde = D_times(m, de);
      for (int i = 0; i < 3; ++i) ASSERT_NEAR(t[i] - sig[i], Dde[i], kRel * sc);
      double again[3] = {s[0], s[1], s[2]}, dep2[3];
      mohr_coulomb_return_principal(again, m, dep2);
      for (int i = 0; i < 3; ++i) ASSERT_NEAR(again[i], s[i], kRel * sc);
      if (m.phi_deg == m.psi_deg && mag < 1e9 && k % 50 == 0) expect_closest_point(m, t, sig, rng);
    }
  }
}

// Tensor version: a rotated in-plane stress returns the principal version's values with the same
// eigenvectors, i.e. R diag(s1', s2') R^T. 1e-10 relative: the eigen-decomposition adds only a few ulps.
TEST(MohrCoulomb, TensorKeepsEigenvectors) {
  for (const MatCase& mc : kMaterials) {
    const Material m = make_material(mc.phi, mc.psi);
    const V3 principal[] = {{-2e6, -25e6, -8e6}, {3e6, -6e6, -1e6}, {2e6, -1e6, 2.5e6}, {-2e6, -30e6, -30e6}};
    for (const V3& p : principal) {
      for (double th : {0.0, 0.3, -1.1, 2.0}) {
        const double c = std::cos(th), s = std::sin(th);
        Stress st{c * c * p[0] + s * s * p[1], s * s * p[0] + c * c * p[1], c * s * (p[0] - p[1]), p[2]};
        double dg = 0;
        const YieldRegion rt = mohr_coulomb_return(st, m, &dg);
        double q[3] = {p[0], p[1], p[2]}, dep[3];
        const YieldRegion rp = mohr_coulomb_return_principal(q, m, dep);
        EXPECT_EQ(rt, rp);
        EXPECT_NE(rt, YieldRegion::elastic) << mc.name;  // every case here is plastic
        const double sc = scale_of(m, p);
        EXPECT_NEAR(st.xx, c * c * q[0] + s * s * q[1], kRel * sc) << mc.name << " th " << th;
        EXPECT_NEAR(st.yy, s * s * q[0] + c * c * q[1], kRel * sc);
        EXPECT_NEAR(st.xy, c * s * (q[0] - q[1]), kRel * sc);
        EXPECT_NEAR(st.zz, q[2], kRel * sc);
        // dgamma_p = sqrt(2/3 e:e) of the principal dep.
        const double mean = (dep[0] + dep[1] + dep[2]) / 3;
        double ee = 0;
        for (double d : dep) ee += (d - mean) * (d - mean);
        EXPECT_NEAR(dg, std::sqrt(2.0 / 3.0 * ee), 1e-10 * dg);
      }
    }
  }
}

// xy = 0 with equal in-plane principal stresses (and near-equal, and subnormal xy): the eigenvector is
// undefined, which must not produce NaN; the result must be admissible.
TEST(MohrCoulomb, TensorDegenerateNoNaN) {
  for (const MatCase& mc : kMaterials) {
    const Material m = make_material(mc.phi, mc.psi);
    const Stress trials[] = {{5e6, 5e6, 0, 5e6},          {-30e6, -30e6, 0, 0},
                             {-30e6, -30e6, 0, -30e6},    {4e6, 4e6, 1e-300, -3e6},
                             {-30e6, -30e6 * (1 + 1e-16), 4.9e-324, 0}, {2e6, 2e6, 0, -1e6}};
    for (Stress st : trials) {
      const double sc = std::max({std::abs(st.xx), std::abs(st.yy), std::abs(st.zz), kC});
      double dg = 0;
      mohr_coulomb_return(st, m, &dg);
      ASSERT_TRUE(std::isfinite(st.xx) && std::isfinite(st.yy) && std::isfinite(st.xy) &&
                  std::isfinite(st.zz) && std::isfinite(dg))
          << mc.name;
      const double c = 0.5 * (st.xx + st.yy), r = std::hypot(0.5 * (st.xx - st.yy), st.xy);
      EXPECT_LE(max_yield(m, {c + r, c - r, st.zz}), kRel * sc);
      EXPECT_NEAR(st.xy, 0.0, kRel * sc);
    }
  }
}

// dgamma_p: untouched on the elastic path, increased on a plastic one, and nullptr is accepted.
TEST(MohrCoulomb, DgammaElasticZeroPlasticPositive) {
  const Material m = make_material(40, 0);
  Stress el{-1e6, -2e6, 0.1e6, -1e6};
  double dg = 0;
  EXPECT_EQ(mohr_coulomb_return(el, m, &dg), YieldRegion::elastic);
  EXPECT_EQ(dg, 0.0);
  Stress pl{0, -20e6, 1e6, -5e6};
  EXPECT_NE(mohr_coulomb_return(pl, m, &dg), YieldRegion::elastic);
  EXPECT_GT(dg, 0.0);
  const double dg1 = dg;
  Stress pl2{0, -20e6, 1e6, -5e6};
  EXPECT_NE(mohr_coulomb_return(pl2, m, nullptr), YieldRegion::elastic);
  EXPECT_EQ(pl2.xx, pl.xx);  // same result without the accumulator
  Stress pl3{0, -20e6, 1e6, -5e6};
  mohr_coulomb_return(pl3, m, &dg);
  EXPECT_NEAR(dg, 2 * dg1, 1e-12 * dg1);  // it adds, it does not overwrite
}

// Uniaxial-compression-like plane-strain trial beyond the UCS = 2C cos(phi)/(1 - sin(phi)) = 12.87 MPa:
// xx = 0 (free lateral), yy = -20 MPa, and zz = nu (xx + yy) = -5 MPa, the plane-strain elastic value.
// With psi = 0 the flow is m = (1, 0, -1) along (xx, zz, yy) sorted, D m = 2G m, so zz is unchanged
// and with D = (20 MPa (1 - sin phi) - 2C cos phi)/2 = 1.274 MPa:
//   xx = -D, yy = -20 MPa + D (= -18.73 MPa), zz = -5 MPa, on f_13 = 0,
//   dgamma_p = sqrt(2/3 * 2 lambda^2) with lambda = D / (2G).
TEST(MohrCoulomb, UniaxialCompressionPlaneStrain) {
  const Material m = make_material(40, 0);
  const double ucs = 2 * kC * m.cos_phi / (1 - m.sin_phi);
  const double syy = -20e6;
  ASSERT_LT(syy, -ucs);
  Stress st{0, syy, 0, kNu * syy};
  double dg = 0;
  EXPECT_EQ(mohr_coulomb_return(st, m, &dg), YieldRegion::shear);
  const double d = (-syy * (1 - m.sin_phi) - 2 * kC * m.cos_phi) / 2;
  EXPECT_NEAR(st.xx, -d, kRel * 20e6);
  EXPECT_NEAR(st.yy, syy + d, kRel * 20e6);
  EXPECT_NEAR(st.yy, -18.726e6, 1e3);  // the stated value, to the digits quoted
  EXPECT_NEAR(st.zz, kNu * syy, kRel * 20e6);
  EXPECT_NEAR(st.xy, 0.0, kRel * 20e6);
  EXPECT_NEAR(f_mc(m, st.xx, st.yy), 0.0, kRel * 20e6);
  // The lateral stress went compressive, so the axial strength exceeds the UCS (MC line slope N_phi).
  const double nphi = (1 + m.sin_phi) / (1 - m.sin_phi);
  EXPECT_NEAR(st.yy, -ucs + nphi * st.xx, kRel * 20e6 * nphi);
  const double lam = d / (2 * m.G);
  EXPECT_NEAR(dg, std::sqrt(4.0 / 3.0) * lam, 1e-10 * lam);
}

// The PCMM groups take the return's elastic test eight trials at a time in vector code
// (mohr_coulomb_elastic_lanes) and skip the return where it passes; the skip is exact only if a
// trial gets the same answer in a batch as alone in the return (scalar code). Checked on random
// trials, on trials within a few ulps of the yield surface (found by bisection on the return
// itself, where a difference in rounding shows: with fused multiply-adds, which the compiler
// forms differently in scalar and vector code, this test failed), and on non-finite trials.
TEST(MohrCoulomb, LanesElasticTestIsTheReturns) {
  const Material m = make_material(30, 10);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  auto left_as_is = [&](const Stress& s) {
    Stress t = s;
    return mohr_coulomb_return(t, m, nullptr) == YieldRegion::elastic;
  };
  std::vector<Stress> trials;
  std::vector<char> borderline;
  for (int k = 0; k < 4000; ++k) {
    const Stress s{2e7 * u(rng), 2e7 * u(rng), 1e7 * u(rng), 2e7 * u(rng)};
    trials.push_back(s), borderline.push_back(0);
    // Scale the trial about its mean onto the yield surface: the largest admissible factor.
    const double p = (s.xx + s.yy + s.zz) / 3;
    auto scaled = [&](double a) { return Stress{p + a * (s.xx - p), p + a * (s.yy - p), a * s.xy, p + a * (s.zz - p)}; };
    if (!left_as_is(scaled(0)) || left_as_is(scaled(64))) continue;
    double lo = 0, hi = 64;
    for (int it = 0; it < 200 && std::nextafter(lo, hi) < hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (left_as_is(scaled(mid)) ? lo : hi) = mid;
    }
    for (double a : {lo, hi, std::nextafter(lo, 0.0), std::nextafter(hi, 100.0)})
      trials.push_back(scaled(a)), borderline.push_back(1);
  }
  trials.push_back({NAN, 0, 0, 0});
  trials.push_back({INFINITY, -INFINITY, 0, 0});
  while (trials.size() % kCstLanes) trials.push_back(trials.front());
  int borderline_plastic = 0;
  for (std::size_t b = 0; b < trials.size(); b += kCstLanes) {
    Stress lane[kCstLanes];
    long elastic[kCstLanes];
    for (int l = 0; l < kCstLanes; ++l) lane[l] = trials[b + l];
    mohr_coulomb_elastic_lanes(lane, m, elastic);
    for (int l = 0; l < kCstLanes; ++l) {
      ASSERT_EQ(elastic[l] != 0, left_as_is(lane[l])) << "trial " << b + l;
      borderline_plastic += b + l < borderline.size() && borderline[b + l] && !elastic[l];
    }
  }
  EXPECT_GT(borderline_plastic, 1000);  // the bisection did put trials on both sides of the surface
}
