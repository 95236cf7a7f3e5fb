// Hertz–Mindlin no-slip contact law of SPEC §13 with its energy accounting and the SPEC §10
// compression work, evaluated on batches of contacts (batch, evaluate below): the host kit's
// force loop, used by minidem (examples/minidem) and the LAMMPS plugin (integrations/lammps).
// Constants per kind of interaction: contact_constants.hpp. The loop is an OpenMP simd loop: build
// with -fopenmp-simd (the dembreak::host target adds it), -fno-math-errno -fno-trapping-math.
//
// For bodies i, j with 1/E* = Σ(1 − ν²)/E, 1/G* = Σ 2(2 − ν)(1 + ν)/E, 1/R* = Σ 1/R,
// 1/m* = Σ 1/m (a wall: R, m → ∞), overlap δ > 0 and tangential displacement δ_t:
//   F_n  = (4/3) E* √R* δ^(3/2),            S_n = 2 E* √(R* δ)
//   F_nd = −2 √(5/6) β √(S_n m*) v_n,        β = ln e / √(ln² e + π²)
//   F_t  = −S_t δ_t − 2 √(5/6) β √(S_t m*) v_t,    S_t = 8 G* √(R* δ),   |F_t| ≤ μ F_n
// In gross slip (|F_t| of the trial above > μ F_n) F_t = μ F_n along the trial force and the
// spring is reset to carry all of it, δ_t = −F_t/S_t (Cundall & Strack 1979; LIGGGHTS's
// tangential_history likewise never puts the damping into the spring): the tangential impulse
// of a sliding contact is then μ∫max(F_n, 0) dt (SPEC §13 [revised 2026-12];
// docs/contact_benchmarks.md). A rescale that keeps the damping
// in the spring, δ_t = −(F_t + c_t v_t)/S_t, leaves it pointing backwards early in a contact,
// where c_t|v_t| > μ F_n, and the contact then sticks below μ F_n while it slides.
// The normal force may be slightly tensile at the end of unloading (damping ∝ δ^(1/4) v_n); that
// is what makes the restitution exactly e, independent of the impact speed (SPEC §13).
//
// Dissipated energy (SPEC §13): per step, the trapezoidal rule on the step's relative
// contact-point displacement Δx = v_rel(t + dt/2)·dt — the displacement velocity Verlet actually
// makes — of the normal damping force (E_norm) and of the whole tangential force (E_tang: damping,
// friction, and the work the Mindlin spring does not give back because S_t changes with δ). Over
// a whole contact E_norm + E_tang is then the kinetic energy lost, to the integrator's O(dt²).
//
// Placement overlap (SPEC §9): a contact that begins deeper than one step of approach explains
// (fragments placed inside their parent, against siblings, neighbours and walls alike) may start
// from that overlap as a baseline δ0: the force then acts on δ − δ0, and δ0 follows δ down as
// the bodies separate. Inserting fragments then creates no elastic energy.
#pragma once

#include <dembreak/compression.hpp>
#include <dembreak/host/contact_constants.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace dembreak::host {

using vec3 = Eigen::Vector3d;

} // namespace dembreak::host

namespace dembreak::host::hertz_mindlin {

/// What a contact remembers between steps.
struct history {
  vec3 tangential_displacement = vec3::Zero(); // m, δ_t
  double e_norm = 0.0;                         // J, normal dissipated energy so far
  double e_tang = 0.0;                         // J, tangential dissipated energy so far
  double overlap = 0.0;                        // m, δ of the last step; > 0 exactly when touching
  double baseline = 0.0;                       // m, δ0 of a contact that began overlapped
  // F_nd·n and F_t of the last step, N. They enter only the trapezoid of the energies, as its
  // first half-term, so single precision costs a relative 6e-8 of one step's work; it makes the
  // history 80 bytes instead of 112, which a dense bed streams from memory every step.
  Eigen::Vector3f normal_damping_force = Eigen::Vector3f::Zero();
  Eigen::Vector3f tangential_force = Eigen::Vector3f::Zero();

  [[nodiscard]] bool touching() const { return overlap > 0.0; }
};
static_assert(sizeof(history) == 80, "the history is what a dense bed streams: keep it small");

/// Up to `lanes` contacts of one step side by side, as structure of arrays: the host gathers
/// them (load_pair or load_body, the shares, load_history), evaluate() computes all lanes in one
/// loop that the compiler vectorizes, the host reads the results and stores the histories back
/// (store_history). Lanes past the ones loaded are computed too, on whatever they hold, and
/// ignored: value-initialise a batch (`batch b{};`) so that they hold numbers.
struct batch {
  static constexpr int lanes = 8;
  // Geometry. A particle pair (is_pair = 1): d = x_i − x_j, the radii and masses of i and j; a
  // body (is_pair = 0): d = the unit normal from the body to i, R* and m* in r_i and m_i, and
  // the overlap.
  alignas(64) double dx[lanes], dy[lanes], dz[lanes], is_pair[lanes], body_overlap[lanes];
  double r_i[lanes], r_j[lanes], m_i[lanes], m_j[lanes];
  double vx[lanes], vy[lanes], vz[lanes]; // m/s, v_i − v_j (or − the body's) at t + dt/2
  double wx[lanes], wy[lanes], wz[lanes]; // m/s, R_i ω_i + R_j ω_j (or R_i ω_i)
  double scale[lanes];
  double e_star[lanes], g_star[lanes], damping[lanes], friction[lanes], root_ratio[lanes];
  // SPEC §10, for a host with breakage: δ_i/δ and δ_j/δ, the shares of the overlap that count
  // towards the bodies' E_comp (0: none).
  double share_i[lanes], share_j[lanes];
  // The history (in and out).
  double tx[lanes], ty[lanes], tz[lanes];    // δ_t
  double ndx[lanes], ndy[lanes], ndz[lanes]; // F_nd·n of the last step
  double ftx[lanes], fty[lanes], ftz[lanes]; // F_t of the last step
  double e_norm[lanes], e_tang[lanes], overlap[lanes], baseline[lanes], touching[lanes];
  // Out, by component: the force on i (−force on j), the lever n × F (the torque on either
  // body is −R n × F), and the unit normal from j to i; the bodies' dE_comp and signed work
  // (SPEC §10, compression::work and net_work) and the contact's closing speed
  // (compression::closing_speed, 0 when open: for compression::approach).
  double force[3][lanes], lever[3][lanes], normal[3][lanes], work_i[lanes], work_j[lanes];
  double net_i[lanes], net_j[lanes];
  double closing[lanes];

  /// Lane l: particles i and j, d = x_i − x_j, v = v_i − v_j, w = R_i ω_i + R_j ω_j, `scale` on
  /// the normal force (SPEC §9 siblings).
  void load_pair(int l, const pair_constants& c, const vec3& d, double radius_i, double radius_j,
                 double mass_i, double mass_j, const vec3& v, const vec3& w, double scale_) {
    dx[l] = d.x(), dy[l] = d.y(), dz[l] = d.z(), is_pair[l] = 1.0;
    r_i[l] = radius_i, r_j[l] = radius_j, m_i[l] = mass_i, m_j[l] = mass_j;
    load_common(l, c, v, w, scale_);
  }
  /// Lane l: particle i and a body, the unit normal from the body to i, the overlap, R* and m*,
  /// v = v_i − v_body, w = R_i ω_i.
  void load_body(int l, const pair_constants& c, const vec3& normal, double overlap_, double r_star,
                 double m_star, const vec3& v, const vec3& w) {
    dx[l] = normal.x(), dy[l] = normal.y(), dz[l] = normal.z(), is_pair[l] = 0.0;
    body_overlap[l] = overlap_, r_i[l] = r_star, m_i[l] = m_star;
    load_common(l, c, v, w, 1.0);
  }
  void load_history(int l, const history& h) {
    tx[l] = h.tangential_displacement.x(), ty[l] = h.tangential_displacement.y();
    tz[l] = h.tangential_displacement.z();
    ndx[l] = h.normal_damping_force.x(), ndy[l] = h.normal_damping_force.y();
    ndz[l] = h.normal_damping_force.z();
    ftx[l] = h.tangential_force.x(), fty[l] = h.tangential_force.y();
    ftz[l] = h.tangential_force.z();
    e_norm[l] = h.e_norm, e_tang[l] = h.e_tang, overlap[l] = h.overlap, baseline[l] = h.baseline;
    touching[l] = h.touching() ? 1.0 : 0.0;
  }
  void store_history(int l, history& h) const {
    h.tangential_displacement = {tx[l], ty[l], tz[l]};
    h.normal_damping_force = vec3(ndx[l], ndy[l], ndz[l]).cast<float>();
    h.tangential_force = vec3(ftx[l], fty[l], ftz[l]).cast<float>();
    h.e_norm = e_norm[l], h.e_tang = e_tang[l], h.overlap = overlap[l], h.baseline = baseline[l];
  }
  /// The part of load_pair and load_body they share: motion, normal-force scale, constants.
  void load_common(int l, const pair_constants& c, const vec3& v, const vec3& w, double scale_) {
    vx[l] = v.x(), vy[l] = v.y(), vz[l] = v.z(), wx[l] = w.x(), wy[l] = w.y(), wz[l] = w.z();
    scale[l] = scale_;
    e_star[l] = c.e_star, g_star[l] = c.g_star, damping[l] = c.damping, friction[l] = c.friction;
    root_ratio[l] = c.root_stiffness_ratio;
  }
  [[nodiscard]] static vec3 at(const double (&v)[3][lanes], int l) {
    return {v[0][l], v[1][l], v[2][l]};
  }
};

/// One step of every lane's contact. `dt` is the step; with `baseline` a contact that begins
/// overlapped starts from that overlap (see above). The histories advance (and their energies);
/// a lane whose overlap is ≤ 0 is open: force zero, history reset except for the energies,
/// which take their last trapezoid. Written without branches so that the loop vectorizes: in a
/// dense bed touching, parting, sliding and sticking contacts follow each other in no order.
/// GCC builds it for AVX-512, AVX2 and plain x86-64 and picks one at load time: 8, 4 or 2
/// lanes at once. The lanes are independent IEEE operations (+ − × ÷ √, no FMA: minidem is built
/// with -ffp-contract=off), so every version gives the same bits as a scalar loop would.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__clang__)
[[gnu::target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")]]
#endif
inline void
evaluate(batch& b, double dt, bool baseline) {
#pragma omp simd
  for (int l = 0; l < batch::lanes; ++l) {
    // Normal and overlap; coincident particle centres get any normal.
    const bool pair = b.is_pair[l] != 0.0;
    const double dist2 = b.dx[l] * b.dx[l] + b.dy[l] * b.dy[l] + b.dz[l] * b.dz[l];
    const double dist = std::sqrt(dist2), inv = 1.0 / dist;
    const bool apart = dist > 0.0;
    const double nx = pair ? (apart ? b.dx[l] * inv : 0.0) : b.dx[l];
    const double ny = pair ? (apart ? b.dy[l] * inv : 0.0) : b.dy[l];
    const double nz = pair ? (apart ? b.dz[l] * inv : 1.0) : b.dz[l];
    const double overlap = pair ? (b.r_i[l] + b.r_j[l]) - dist : b.body_overlap[l];
    // R* and m* (SPEC §13), given for a body.
    const double r_star = pair ? b.r_i[l] * b.r_j[l] / (b.r_i[l] + b.r_j[l]) : b.r_i[l];
    const double m_star = pair ? b.m_i[l] * b.m_j[l] / (b.m_i[l] + b.m_j[l]) : b.m_i[l];
    // v_rel = v − w × n, the contact point's relative velocity; Δx = v_rel dt.
    const double vx = b.vx[l] - (b.wy[l] * nz - b.wz[l] * ny);
    const double vy = b.vy[l] - (b.wz[l] * nx - b.wx[l] * nz);
    const double vz = b.vz[l] - (b.wx[l] * ny - b.wy[l] * nx);
    const double sx = vx * dt, sy = vy * dt, sz = vz * dt;
    const bool closed = !(overlap > 0.0);
    const double v_n = vx * nx + vy * ny + vz * nz;
    // δ(t) − δ(t − dt) when loading (SPEC §10); a contact that begins already overlapping
    // (fragments placed inside their parent, SPEC §9) did not load by its whole overlap in one
    // step: the approach only.
    const double change =
        b.touching[l] != 0.0 ? overlap - b.overlap[l] : std::min(overlap, -v_n * dt);

    const double start = std::max(0.0, overlap + std::min(0.0, v_n) * dt); // beyond one approach
    const double base =
        std::min((baseline & (b.touching[l] == 0.0)) ? start : b.baseline[l], overlap);
    const double delta = overlap - base; // δ − δ0, what the force acts on
    const double root = std::sqrt(r_star * delta);
    const double s_n = 2.0 * b.e_star[l] * root; // N/m
    const double s_t = 8.0 * b.g_star[l] * root; // N/m
    const double vtx = vx - v_n * nx, vty = vy - v_n * ny, vtz = vz - v_n * nz;

    const double f_elastic = (2.0 / 3.0) * s_n * delta * b.scale[l]; // (4/3) E* √R* δ^(3/2)
    const double root_n = std::sqrt(s_n * m_star);
    const double f_damping = -b.damping[l] * root_n * v_n * b.scale[l];
    const double f_n = f_elastic + f_damping;

    // δ_t: rotated into the current tangent plane (magnitude kept), then advanced by v_t dt.
    const double old2 = b.tx[l] * b.tx[l] + b.ty[l] * b.ty[l] + b.tz[l] * b.tz[l];
    const double along = nx * b.tx[l] + ny * b.ty[l] + nz * b.tz[l];
    double tx = b.tx[l] - along * nx, ty = b.ty[l] - along * ny, tz = b.tz[l] - along * nz;
    const double new2 = tx * tx + ty * ty + tz * tz;
    const double ratio = std::sqrt(old2 / new2);
    const double keep = ((old2 > 0.0) & (new2 > 0.0)) ? ratio : 1.0;
    tx = tx * keep + vtx * dt, ty = ty * keep + vty * dt, tz = tz * keep + vtz * dt;
    const double c_t = b.damping[l] * b.root_ratio[l] * root_n; // √(S_t m*) = √(S_t/S_n)·√(S_n m*)
    double ftx = -s_t * tx - c_t * vtx, fty = -s_t * ty - c_t * vty, ftz = -s_t * tz - c_t * vtz;
    // Sliding (Cundall & Strack 1979's rescale): the total F_t is set to μ F_n along the trial
    // force, and the spring alone carries it, δ_t = −F_t/S_t, so that it points against the
    // slip and the next step starts from the Coulomb force.
    const double limit = b.friction[l] * std::max(f_n, 0.0);
    const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
    const bool sliding = ft2 > limit * limit;
    const double at_limit = limit / std::sqrt(ft2);
    const double cut = sliding ? at_limit : 1.0;
    ftx *= cut, fty *= cut, ftz *= cut;
    const double inverse = -1.0 / s_t;
    const double back = s_t > 0.0 ? inverse : 0.0;
    tx = sliding ? ftx * back : tx;
    ty = sliding ? fty * back : ty;
    tz = sliding ? ftz * back : tz;

    // An open lane has no force; its energies take the last trapezoid all the same (F = 0 at the
    // end), and a lane that was not touching adds nothing (its history is zero).
    const double fd = closed ? 0.0 : f_damping;
    ftx = closed ? 0.0 : ftx, fty = closed ? 0.0 : fty, ftz = closed ? 0.0 : ftz;
    const double fndx = fd * nx, fndy = fd * ny, fndz = fd * nz;
    b.e_norm[l] -= 0.5 * ((b.ndx[l] + fndx) * sx + (b.ndy[l] + fndy) * sy + (b.ndz[l] + fndz) * sz);
    b.e_tang[l] -= 0.5 * ((b.ftx[l] + ftx) * sx + (b.fty[l] + fty) * sy + (b.ftz[l] + ftz) * sz);
    b.tx[l] = closed ? 0.0 : tx, b.ty[l] = closed ? 0.0 : ty, b.tz[l] = closed ? 0.0 : tz;
    b.ndx[l] = fndx, b.ndy[l] = fndy, b.ndz[l] = fndz;
    b.ftx[l] = ftx, b.fty[l] = fty, b.ftz[l] = ftz;
    b.overlap[l] = closed ? 0.0 : overlap;
    b.baseline[l] = closed ? 0.0 : base;
    b.touching[l] = closed ? 0.0 : 1.0;
    const double fnc = closed ? 0.0 : f_n;
    const double fx = fnc * nx + ftx, fy = fnc * ny + fty, fz = fnc * nz + ftz;
    b.force[0][l] = fx, b.force[1][l] = fy, b.force[2][l] = fz;
    b.lever[0][l] = ny * fz - nz * fy, b.lever[1][l] = nz * fx - nx * fz;
    b.lever[2][l] = nx * fy - ny * fx;
    b.normal[0][l] = nx, b.normal[1][l] = ny, b.normal[2][l] = nz;
    // SPEC §10: dE_comp = F_n·max(0, δ_i(t) − δ_i(t − dt)), F_n + F_nd.
    b.work_i[l] = dembreak::compression::work(fnc, b.share_i[l] * change);
    b.work_j[l] = dembreak::compression::work(fnc, b.share_j[l] * change);
    b.net_i[l] = dembreak::compression::net_work(fnc, b.share_i[l] * change);
    b.net_j[l] = dembreak::compression::net_work(fnc, b.share_j[l] * change);
    b.closing[l] = closed ? 0.0 : dembreak::compression::closing_speed(v_n);
  }
}

} // namespace dembreak::host::hertz_mindlin
