#include "cdem/fem/static_elastic.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <string>

#include "cdem/fem/errors.hpp"

namespace cdem {
namespace {

const std::string kSource = "solve_static_elastic";

using Mat36 = Eigen::Matrix<double, 3, 6>;
using Mat66 = Eigen::Matrix<double, 6, 6>;
using SpMat = Eigen::SparseMatrix<double>;  // column-major, int indices: what cholmod_* (not cholmod_l_*) takes

// The strain-displacement matrix of a constant-strain triangle, strain = (exx, eyy, gamma_xy) = B u_e
// with u_e = (ux0, uy0, ux1, uy1, ux2, uy2). dN_i/dx = (y_j - y_k) / 2S, dN_i/dy = (x_k - x_j) / 2S
// for (i, j, k) cyclic: the same gradient as the edge-normal (Gauss) form of docs/method.md 5, P6.
Mat36 strain_displacement(const TriMesh& mesh, int e, double* area) {
  const auto& t = mesh.tri[e];
  const double two_s = twice_signed_area(mesh, e);
  Mat36 B = Mat36::Zero();
  for (int i = 0; i < 3; ++i) {
    const int j = t[(i + 1) % 3], k = t[(i + 2) % 3];
    const double dNdx = (mesh.xy[2 * j + 1] - mesh.xy[2 * k + 1]) / two_s;
    const double dNdy = (mesh.xy[2 * k] - mesh.xy[2 * j]) / two_s;
    B(0, 2 * i) = dNdx;
    B(1, 2 * i + 1) = dNdy;
    B(2, 2 * i) = dNdy;
    B(2, 2 * i + 1) = dNdx;
  }
  *area = 0.5 * two_s;
  return B;
}

// Union-find root of node a (path halving).
int find_root(std::vector<int>& parent, int a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}

// A rigid motion costs no strain energy, so K restricted to the free dofs is singular iff some rigid
// motion of a connected piece of the mesh vanishes at every fixed dof of that piece. Check each piece
// (nodes joined through elements) before factorising, so "not enough supports" gets a message that
// says which motion is free. Mechanisms this misses (pieces hinged at one node) are left to the
// factorisation check in solve_static_elastic.
void check_supports(const TriMesh& mesh, const std::vector<std::uint8_t>& fixed) {
  const int n = mesh.num_nodes();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& t : mesh.tri)
    for (int k = 1; k < 3; ++k) parent[find_root(parent, t[k])] = find_root(parent, t[0]);

  // Per piece: centroid and size, so the rotation column is scaled like the translation columns.
  struct Piece {
    int first_node = -1, count = 0;
    double sx = 0, sy = 0, xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();  // sum of r r^T over the piece's fixed dofs
  };
  std::vector<Piece> piece(n);
  for (int a = 0; a < n; ++a) {
    Piece& p = piece[find_root(parent, a)];
    const double x = mesh.xy[2 * a], y = mesh.xy[2 * a + 1];
    if (p.first_node < 0) p.first_node = a;
    ++p.count;
    p.sx += x, p.sy += y;
    p.xmin = std::min(p.xmin, x), p.xmax = std::max(p.xmax, x);
    p.ymin = std::min(p.ymin, y), p.ymax = std::max(p.ymax, y);
  }
  // Rigid motion (a, b, c) about the centroid: ux = a - c (y - yc), uy = b + c (x - xc), with
  // c' = c L as the unknown. A fixed x dof imposes (1, 0, -(y - yc)/L) . (a, b, c') = 0, a fixed y
  // dof (0, 1, (x - xc)/L) . (a, b, c') = 0.
  for (int a = 0; a < n; ++a) {
    Piece& p = piece[find_root(parent, a)];
    const double L = std::hypot(p.xmax - p.xmin, p.ymax - p.ymin);
    const double dx = (mesh.xy[2 * a] - p.sx / p.count) / L, dy = (mesh.xy[2 * a + 1] - p.sy / p.count) / L;
    if (fixed[2 * a]) {
      const Eigen::Vector3d r(1, 0, -dy);
      p.M += r * r.transpose();
    }
    if (fixed[2 * a + 1]) {
      const Eigen::Vector3d r(0, 1, dx);
      p.M += r * r.transpose();
    }
  }
  for (int a = 0; a < n; ++a) {
    const Piece& p = piece[a];
    if (p.count == 0) continue;  // not a root
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(p.M);
    // Rows are O(1), so a restrained piece has eigenvalues O(1); rank deficiency leaves ~1e-16.
    const double tol = 1e-12 * p.M.trace();
    int free_motions = 0;
    for (int k = 0; k < 3; ++k) free_motions += eig.eigenvalues()(k) <= tol;
    if (free_motions == 0) continue;
    const Eigen::Vector3d v = eig.eigenvectors().col(0);  // an unrestrained motion
    const double L = std::hypot(p.xmax - p.xmin, p.ymax - p.ymin);
    const double xc = p.sx / p.count, yc = p.sy / p.count;
    std::ostringstream os;
    os << kSource << ": not enough supports: the piece of mesh holding node " << p.first_node << " ("
       << p.count << " nodes) has " << free_motions << " of its 3 rigid motions unrestrained; it can still ";
    if (std::abs(v(2)) > 1e-6) {
      const double c = v(2) / L;
      // Round-off of the eigenvector leaves ~1e-15 L in a centre at the origin: print it as 0.
      auto clean = [L](double z) { return std::abs(z) < 1e-9 * L ? 0.0 : z; };
      os << "rotate rigidly about (" << clean(xc - v(1) / c) << ", " << clean(yc + v(0) / c) << ")";
    } else {
      os << "translate rigidly along (" << v(0) / v.head<2>().norm() << ", " << v(1) / v.head<2>().norm()
         << ")";
    }
    os << "; fix more dofs so that K is positive definite";
    throw InputError(os.str());
  }
}

// CHOLMOD's supernodal LL^T, with its diagonal-ratio condition estimate exposed: a mechanism that
// check_supports cannot see (two pieces sharing one node) gives a pivot that rounding leaves at
// about eps times the others, which may pass as positive.
class Cholesky : public Eigen::CholmodSupernodalLLT<SpMat, Eigen::Lower> {
 public:
  // (min diag L / max diag L)^2, a lower bound on the reciprocal condition number of K.
  double rcond() { return cholmod_rcond(m_cholmodFactor, &cholmod()); }
};

}  // namespace

StaticSolution solve_static_elastic(const TriMesh& mesh, double E, double nu, double rho,
                                    std::array<double, 2> gravity, const std::vector<std::uint8_t>& fixed) {
  return solve_static_elastic(mesh, E, nu, rho, gravity, fixed,
                              std::vector<double>(2 * static_cast<std::size_t>(mesh.num_nodes()), 0.0));
}

StaticSolution solve_static_elastic(const TriMesh& mesh, double E, double nu, double rho,
                                    std::array<double, 2> gravity, const std::vector<std::uint8_t>& fixed,
                                    const std::vector<double>& prescribed) {
  // 1. Check the input: every failure here is the caller's, so it is an InputError.
  check_mesh(mesh, kSource);
  const int n = mesh.num_nodes();
  const std::size_t ndof = 2 * static_cast<std::size_t>(n);
  if (!(E > 0) || !std::isfinite(E)) throw InputError(kSource + ": Young's modulus E must be > 0 and finite");
  // nu -> 0.5 makes lambda infinite (incompressible); nu <= -1 makes G <= 0.
  if (!(nu > -1 && nu < 0.5)) throw InputError(kSource + ": Poisson's ratio must lie in (-1, 0.5)");
  if (!(rho >= 0) || !std::isfinite(rho)) throw InputError(kSource + ": density must be >= 0 and finite");
  if (!std::isfinite(gravity[0]) || !std::isfinite(gravity[1]))
    throw InputError(kSource + ": gravity must be finite");
  if (fixed.size() != ndof || prescribed.size() != ndof) {
    std::ostringstream os;
    os << kSource << ": `fixed` and `prescribed` need 2 entries per node (" << ndof << "), got "
       << fixed.size() << " and " << prescribed.size();
    throw InputError(os.str());
  }
  for (std::size_t d = 0; d < ndof; ++d)
    if (fixed[d] && !std::isfinite(prescribed[d])) {
      std::ostringstream os;
      os << kSource << ": prescribed displacement of node " << d / 2 << " component " << d % 2
         << " is not finite";
      throw InputError(os.str());
    }
  // A node in no element has no stiffness: its free dofs would make K singular.
  std::vector<char> used(n, 0);
  for (const auto& t : mesh.tri)
    for (int a : t) used[a] = 1;
  for (int a = 0; a < n; ++a)
    if (!used[a] && !(fixed[2 * a] && fixed[2 * a + 1])) {
      std::ostringstream os;
      os << kSource << ": node " << a << " belongs to no element and is not fixed, so it has no stiffness";
      throw InputError(os.str());
    }
  check_supports(mesh, fixed);

  // 2. Number the free dofs; fixed ones are eliminated (eq = -1).
  std::vector<int> eq(ndof, -1);
  int nfree = 0;
  for (std::size_t d = 0; d < ndof; ++d)
    if (!fixed[d]) eq[d] = nfree++;

  // 3. Assemble K_ff and f_f = f - K_fp u_p, element by element.
  // Plane-strain D on (exx, eyy, gamma_xy): sigma_ij = 2G eps_ij + lambda theta delta_ij,
  // lambda = K - 2G/3 (docs/method.md 5, P8). With gamma_xy = 2 eps_xy the shear entry is G.
  const double G = shear_modulus(E, nu), lambda = bulk_modulus(E, nu) - 2 * G / 3;
  Eigen::Matrix3d D;
  D << lambda + 2 * G, lambda, 0,  //
      lambda, lambda + 2 * G, 0,   //
      0, 0, G;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(36 * mesh.tri.size());
  Eigen::VectorXd f = Eigen::VectorXd::Zero(nfree);
  std::vector<Mat36> B(mesh.tri.size());  // kept for the stress recovery in step 5
  for (int e = 0; e < mesh.num_elements(); ++e) {
    double S = 0;
    B[e] = strain_displacement(mesh, e, &S);
    const Mat66 Ke = S * B[e].transpose() * D * B[e];
    const auto& t = mesh.tri[e];
    int gdof[6];
    for (int i = 0; i < 3; ++i) gdof[2 * i] = 2 * t[i], gdof[2 * i + 1] = 2 * t[i] + 1;
    for (int r = 0; r < 6; ++r) {
      const int er = eq[gdof[r]];
      if (er < 0) continue;
      // Body force lumped a third per corner (consistent with the lumped mass rho S / 3, docs/method.md 9).
      f(er) += rho * gravity[r % 2] * S / 3;
      for (int c = 0; c < 6; ++c) {
        const int ec = eq[gdof[c]];
        if (ec >= 0)
          triplets.emplace_back(er, ec, Ke(r, c));
        else
          f(er) -= Ke(r, c) * prescribed[gdof[c]];
      }
    }
  }
  SpMat K(nfree, nfree);
  K.setFromTriplets(triplets.begin(), triplets.end());  // sums duplicates

  // 4. Factorise and solve. Everything left singular after check_supports is a mechanism.
  StaticSolution sol;
  sol.u.assign(ndof, 0.0);
  for (std::size_t d = 0; d < ndof; ++d)
    if (fixed[d]) sol.u[d] = prescribed[d];
  if (nfree > 0) {
    Cholesky chol;
    chol.cholmod().print = 0;  // we report failures ourselves, as InputError
    chol.compute(K);
    // A threshold far below any real mesh (rcond ~ (h/L)^2 at worst) but far above the ~1e-16 that a
    // rounded zero pivot gives.
    constexpr double kMinRcond = 1e-13;
    const double rc = chol.info() == Eigen::Success ? chol.rcond() : 0.0;
    if (chol.info() != Eigen::Success || !(rc > kMinRcond)) {
      std::ostringstream os;
      os << kSource << ": the stiffness matrix is singular (CHOLMOD ";
      if (chol.info() != Eigen::Success)
        os << "found it not positive definite";
      else
        os << "rcond estimate " << rc;
      os << "): a mechanism, such as parts of the mesh joined at a single node, or too few supports";
      throw InputError(os.str());
    }
    const Eigen::VectorXd uf = chol.solve(f);
    if (chol.info() != Eigen::Success) throw InputError(kSource + ": CHOLMOD failed to solve");
    const double fnorm = f.norm();
    sol.residual_rel = fnorm > 0 ? (K * uf - f).norm() / fnorm : (K * uf).norm();
    for (std::size_t d = 0; d < ndof; ++d)
      if (eq[d] >= 0) sol.u[d] = uf(eq[d]);
  }

  // 5. Stress per element from its constant strain; sigma_zz = lambda theta = nu (sxx + syy) because
  // eps_zz = 0 (plane strain).
  sol.stress.resize(mesh.tri.size());
  for (int e = 0; e < mesh.num_elements(); ++e) {
    const auto& t = mesh.tri[e];
    Eigen::Matrix<double, 6, 1> ue;
    for (int i = 0; i < 3; ++i) ue(2 * i) = sol.u[2 * t[i]], ue(2 * i + 1) = sol.u[2 * t[i] + 1];
    const Eigen::Vector3d eps = B[e] * ue;
    const Eigen::Vector3d sig = D * eps;
    sol.stress[e] = Stress{sig(0), sig(1), sig(2), lambda * (eps(0) + eps(1))};
  }
  return sol;
}

}  // namespace cdem
