// The weighted and capped rules (beside SPEC §7): single families in a mass window, drawn with
// maximum-entropy weights that make the class means μ_i exact; the capped rule (the default,
// docs/families.md) also keeps every family within its parent's mass.
//
// Each family is accepted alone within a mass window and the accepted families get importance
// weights (maximum entropy: w_f ∝ exp(λ·c_f), the exponential tilting of the accepted sample) with
// Σ_f w_f c_{f,i} = μ_i for every class, so that the class means are the theory's exactly while no
// family is far from its parent's mass. With batches (batch.hpp) the class means are right but a
// single family's mass is not (at t10 = 6 % and a 25 % minimum its kept mass has a standard
// deviation of about half a parent), and a mass-balance policy then tops light families up with
// the finest fragments and trims heavy ones; accepting single families without weights keeps the
// mass but biases the means of classes that hold less than one fragment on average (a coarse
// fragment takes its family out of the window).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "../errors.hpp"
#include "../random.hpp"
#include "binomial.hpp"
#include "classes.hpp"
#include "params.hpp"
#include "set.hpp"

namespace dembreak::families {

/// Maximum-entropy weights of a sample of families (exponential tilting): the w_f closest to
/// uniform in Kullback–Leibler divergence with Σ_f w_f c_{f,i} = μ_i for every class with μ_i > 0
/// (classes with μ_i = 0 are not constrained). w_f ∝ exp(λ·c_f), λ the minimiser of the convex
/// dual log Σ_f exp(λ·(c_f − μ)), found by Newton's method with a backtracking line search.
/// Returns nothing if μ is not inside the convex hull of the sample (a class that no family holds
/// more, or less, of than μ_i) or Newton does not reach max_i |Σ w_f c_fi − μ_i|/μ_i ≤ tolerance in
/// `iterations` steps.
[[nodiscard]] inline std::optional<std::vector<double>>
max_entropy_weights(std::span<const std::uint32_t> counts, std::span<const double> mu,
                    double tolerance, int iterations) {
  const std::size_t n = mu.size();
  if (n == 0 || counts.empty() || counts.size() % n != 0)
    return std::nullopt;
  const Eigen::Index families = Eigen::Index(counts.size() / n);
  std::vector<std::size_t> constrained;
  for (std::size_t i = 0; i < n; ++i)
    if (mu[i] > 0.0)
      constrained.push_back(i);
  const Eigen::Index k = Eigen::Index(constrained.size());
  Eigen::MatrixXd x(families, k); // c_f − μ, one row per family
  for (Eigen::Index f = 0; f < families; ++f)
    for (Eigen::Index j = 0; j < k; ++j) {
      const std::size_t i = constrained[std::size_t(j)];
      x(f, j) = double(counts[std::size_t(f) * n + i]) - mu[i];
    }
  Eigen::VectorXd scale(k); // μ_i of the constrained classes
  for (Eigen::Index j = 0; j < k; ++j) {
    scale(j) = mu[constrained[std::size_t(j)]];
    if (!(x.col(j).minCoeff() < 0.0 && x.col(j).maxCoeff() > 0.0))
      return std::nullopt; // μ_i is at or outside the sample's range of class i
  }
  if (k == 0)
    return std::vector<double>(static_cast<std::size_t>(families), 1.0 / double(families));
  // φ(λ) = log Σ_f exp(s_f), s = xλ; w = softmax(s); ∇φ = xᵀw; ∇²φ = xᵀ diag(w) x − ∇φ∇φᵀ.
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(k);
  Eigen::VectorXd w(families);
  const auto evaluate = [&](const Eigen::VectorXd& l, Eigen::VectorXd& weights) {
    const Eigen::VectorXd s = x * l;
    const double top = s.maxCoeff();
    weights = (s.array() - top).exp();
    const double z = weights.sum();
    weights /= z;
    return top + std::log(z);
  };
  double phi = evaluate(lambda, w);
  Eigen::VectorXd trial_w(families);
  for (int it = 0; it <= iterations; ++it) {
    const Eigen::VectorXd gradient = x.transpose() * w;
    if ((gradient.array().abs() / scale.array()).maxCoeff() <= tolerance) {
      std::vector<double> out(static_cast<std::size_t>(families));
      for (Eigen::Index f = 0; f < families; ++f)
        out[std::size_t(f)] = w(f);
      return out;
    }
    if (it == iterations || !std::isfinite(phi))
      break;
    const Eigen::MatrixXd hessian =
        x.transpose() * w.asDiagonal() * x - gradient * gradient.transpose();
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(hessian);
    if (ldlt.info() != Eigen::Success)
      break;
    const Eigen::VectorXd step = ldlt.solve(-gradient);
    const double slope = gradient.dot(step);
    if (!step.allFinite() || !(slope < 0.0))
      break;
    double t = 1.0;
    bool moved = false;
    for (int halving = 0; halving < 60; ++halving, t *= 0.5) {
      const Eigen::VectorXd trial = lambda + t * step;
      const double trial_phi = evaluate(trial, trial_w);
      if (trial_phi <= phi + 1e-4 * t * slope) {
        lambda = trial;
        phi = trial_phi;
        w.swap(trial_w);
        moved = true;
        break;
      }
    }
    if (!moved)
      break;
  }
  return std::nullopt;
}

/// The effective number of families of normalised weights, 1/Σ w_f² (Kish): size() if uniform.
[[nodiscard]] inline double effective_count(std::span<const double> w) noexcept {
  double sum = 0.0, squares = 0.0;
  for (const double x : w) {
    sum += x;
    squares += x * x;
  }
  return squares > 0.0 ? sum * sum / squares : 0.0;
}

/// rule::weighted and rule::capped: whether a single family of relative mass m = Σ c_i D_i³ is
/// kept. Its window is [Σw_i − h, Σw_i + h], h = max(tol·Σw_i, D_n³) (at least one fragment of
/// the finest class, else at large t10, where Σw_i is small, the window is narrower than the
/// finest fragment and no sample of families can meet the means). A family whose largest fragment
/// alone reaches the window's half (D_top³ > (Σw_i − h)/2) is kept with any mass up to its
/// parent's, [Σw_i − h, max(1, Σw_i + h)]: in the first window it could hold little else, such
/// families would be too rare among those drawn, and the μ_i of its class could not be met.
/// `capped` (rule::capped) caps either window at the parent's mass, m ≤ 1: at t10 ≈ 1–3 %, where
/// Σw_i + h > 1, no family weighs more than its parent. `mass` holds D_i³.
[[nodiscard]] inline bool within_family_window(std::span<const std::uint32_t> c,
                                               std::span<const double> mass, double m,
                                               double theory, double tolerance,
                                               bool capped = false) noexcept {
  double top = 0.0; // D_top³ of the largest fragment
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] > 0) {
      top = mass[i];
      break;
    }
  const double half = std::max(tolerance * theory, mass.back());
  const double upper = top > 0.5 * (theory - half) ? std::max(1.0, theory + half) : theory + half;
  return m >= theory - half && m <= (capped ? std::min(1.0, upper) : upper);
}

/// rule::weighted (`capped`: rule::capped) for one t10: single families in their window
/// (within_family_window) with weights from max_entropy_weights; while those do not converge, or
/// their effective_count is below params::min_effective_fraction·count, the set is doubled (more
/// families from the same stream) up to params::max_families (then convergence_error if they do
/// not converge); so a set may hold more than `count` families.
[[nodiscard]] inline family_set weighted_families(double t10, classes c, const params& p,
                                                  std::size_t count, random::stream& rng,
                                                  bool capped = false) {
  const std::size_t n = c.size.size();
  const detail::family_sampler sampler(c);
  const char* rule_name = capped ? "capped" : "weighted";
  std::vector<std::uint32_t> counts;
  std::size_t target = std::min(count, p.max_families);
  counts.reserve(target * n);
  std::vector<std::uint32_t> drawn(n);
  std::vector<double> goal(n); // shrunk class means (rule::capped)
  for (;;) {
    for (int rejected = 0; counts.size() < target * n;) {
      double mass = 0.0;
      sampler.draw(drawn.data(), rng, mass);
      if (within_family_window(drawn, sampler.mass, mass, sampler.theory, p.batch_tolerance,
                               capped)) {
        counts.insert(counts.end(), drawn.begin(), drawn.end());
        rejected = 0;
      } else if (++rejected == p.max_batches) {
        throw convergence_error("families::generate (rule " + std::string(rule_name) +
                                "): " + std::to_string(p.max_batches) +
                                " families in a row rejected (outside their mass window, "
                                "batch_tolerance = " +
                                std::to_string(p.batch_tolerance) +
                                ") at t10 = " + std::to_string(t10) + " %");
      }
    }
    auto w = max_entropy_weights(counts, sampler.mu, p.weight_tolerance, p.weight_iterations);
    // rule::capped at t10 ≈ 1 %: families at most their parent's mass cannot reach every μ_i
    // (with the copper ore's curve at most 99.82 % of them together, whatever the sample); once
    // the set holds 16·count families the means are shrunk together, by 0.1 %, 0.2 %, 0.4 %, ...
    // up to 3.2 %, to the first that the weights meet.
    const bool shrinkable = capped && target >= std::min(p.max_families, 16 * count);
    for (double shrink = 1e-3; !w && shrinkable && shrink <= 0.032; shrink *= 2.0) {
      for (std::size_t i = 0; i < n; ++i)
        goal[i] = (1.0 - shrink) * sampler.mu[i];
      w = max_entropy_weights(counts, goal, p.weight_tolerance, p.weight_iterations);
    }
    if (w && (target >= p.max_families ||
              effective_count(*w) >= p.min_effective_fraction * double(count)))
      return family_set(t10, std::move(c), std::move(counts), std::move(*w));
    if (!w && target >= p.max_families)
      throw convergence_error("families::generate (rule " + std::string(rule_name) +
                              "): max_families = " + std::to_string(p.max_families) +
                              " families do not reach the class means mu_i (weight_tolerance = " +
                              std::to_string(p.weight_tolerance) +
                              ", weight_iterations = " + std::to_string(p.weight_iterations) +
                              (capped ? ", nor mu_i shrunk by 3.2 %" : "") +
                              ") at t10 = " + std::to_string(t10) + " %");
    target = std::min(2 * target, p.max_families);
  }
}

} // namespace dembreak::families
