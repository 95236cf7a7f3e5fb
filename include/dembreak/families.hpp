// Fragment families and the family table (SPEC §7; das Chagas 2019, III.2.3, III.3, Table III.1).
//
// A family is a list of counts c_i of fragments of relative size D_i = r^i (fragment diameter
// D_i·d), i = 1..n_c. Families for one t10 are drawn in batches of ten with binomial counts of
// mean μ_i = w_i/D_i³, w_i = P(D_{i−1}) − P(D_i) the mass retained in class i, and a batch is kept
// only if its mass is within ±5 % of theory (rule::batch). A family_table holds a family_set per
// t10 grid value.
//
// rule::weighted (beside the SPEC, not in the dissertation) accepts each family alone within a mass
// window and gives the accepted families importance weights (maximum entropy: w_f ∝ exp(λ·c_f),
// the exponential tilting of the accepted sample) with Σ_f w_f c_{f,i} = μ_i for every class, so
// that the class means are the theory's exactly while no family is far from its parent's mass.
// With batches the class means are right but a single family's mass is not (at t10 = 6 % and a
// 25 % minimum its kept mass has a standard deviation of about half a parent), and a mass-balance
// policy then tops light families up with the finest fragments and trims heavy ones; accepting
// single families without weights keeps the mass but biases the means of classes that hold less
// than one fragment on average (a coarse fragment takes its family out of the window).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <boost/math/distributions/binomial.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "appearance.hpp"
#include "detail/math_policy.hpp"
#include "errors.hpp"
#include "random.hpp"

namespace dembreak::families {

/// How the families of one t10 are accepted and drawn at breakage (SPEC §7).
enum class rule {
  batch, // SPEC §7: batches of batch_size within ±batch_tolerance of batch_size·Σw_i; a family
         // is drawn uniformly
  weighted, // each family alone within ±batch_tolerance of Σw_i (at least ± one finest fragment;
            // up to its parent's mass if its largest fragment alone fills half the window:
            // within_family_window); drawn with maximum-entropy weights that make the class
            // means μ_i exact (max_entropy_weights)
};

[[nodiscard]] constexpr const char* rule_name(rule r) noexcept {
  return r == rule::weighted ? "weighted" : "batch";
}

/// The rule of a name, "batch" or "weighted"; invalid_parameter otherwise.
[[nodiscard]] inline rule rule_named(std::string_view name) {
  if (name == "batch")
    return rule::batch;
  if (name == "weighted")
    return rule::weighted;
  throw invalid_parameter("families.rule = '" + std::string(name) + "' (valid: batch, weighted)");
}

struct params {
  double ratio = 0.84089641525371454; // -, r = 2^(−1/4): D_i = r^i (Table III.1 uses 0.8)
  int classes = 10;                   // -, n_c, number of size classes
  double min_relative_size = 0.0;     // -, classes with D_i below this fraction are fines (§8)
  int batch_size = 10;                // families drawn per batch (rule::batch only)
  double batch_tolerance = 0.05;      // -, a batch (rule::weighted: a family) is kept within ±this
                                      // of its theoretical mass
  int max_batches = 10000;            // rejected batches per t10 (rule::weighted: rejected families
                                      // in a row) before a convergence_error
  families::rule rule = families::rule::batch;
  double weight_tolerance = 1e-10;     // -, rule::weighted: |Σ_f w_f c_fi − μ_i| ≤ this·μ_i
  int weight_iterations = 100;         // rule::weighted: Newton iterations per solve
  std::size_t max_families = 1u << 16; // rule::weighted: a set whose weights do not converge is
                                       // doubled up to this many families, then convergence_error
  double min_effective_fraction = 0.25; // -, rule::weighted: the set is also doubled (up to
                                        // max_families) while its effective number of families
                                        // 1/Σw_f² is below this fraction of the count asked for

  void validate() const {
    require(std::isfinite(ratio) && ratio > 0.0 && ratio < 1.0, "families.ratio", ratio,
            "in (0, 1)");
    require(classes >= 1 && classes <= 200, "families.classes", classes, "in [1, 200]");
    require(std::isfinite(min_relative_size) && min_relative_size >= 0.0 &&
                min_relative_size <= ratio,
            "families.min_relative_size", min_relative_size,
            "in [0, ratio] (at least the largest class must be kept)");
    require(batch_size >= 1, "families.batch_size", batch_size, ">= 1");
    require(std::isfinite(batch_tolerance) && batch_tolerance > 0.0, "families.batch_tolerance",
            batch_tolerance, "finite and > 0");
    require(max_batches >= 1, "families.max_batches", max_batches, ">= 1");
    require(rule == families::rule::batch || rule == families::rule::weighted, "families.rule",
            double(static_cast<int>(rule)), "rule::batch (0) or rule::weighted (1)");
    require(std::isfinite(weight_tolerance) && weight_tolerance > 0.0 && weight_tolerance < 1.0,
            "families.weight_tolerance", weight_tolerance, "in (0, 1)");
    require(weight_iterations >= 1, "families.weight_iterations", weight_iterations, ">= 1");
    require(max_families >= 1, "families.max_families", double(max_families), ">= 1");
    require(std::isfinite(min_effective_fraction) && min_effective_fraction >= 0.0 &&
                min_effective_fraction <= 1.0,
            "families.min_effective_fraction", min_effective_fraction, "in [0, 1]");
  }

  /// Number of classes kept: those with D_i ≥ min_relative_size (to rounding: r^8 = 0.25).
  [[nodiscard]] int kept_classes() const {
    int n = 0;
    while (n < classes && std::pow(ratio, n + 1) >= min_relative_size * (1.0 - 1e-12))
      ++n;
    return n;
  }
};

/// Draw from Binomial(n, p) by inversion: the smallest k with F(k) ≥ u (exact, not approximate).
/// Sequential search with the pmf recurrence for n ≤ 1000 (where (1 − p)^n cannot underflow,
/// since p ≤ ½ here); Boost.Math's quantile (rounded up, i.e. the same definition) beyond.
[[nodiscard]] inline std::uint32_t binomial(std::uint32_t n, double p, double u) {
  if (n > 1000) {
    using policy = boost::math::policies::policy<
        boost::math::policies::promote_double<false>,
        boost::math::policies::discrete_quantile<boost::math::policies::integer_round_up>>;
    return static_cast<std::uint32_t>(
        boost::math::quantile(boost::math::binomial_distribution<double, policy>(n, p), u));
  }
  const double odds = p / (1.0 - p);
  double pmf = std::pow(1.0 - p, n);
  double cdf = pmf;
  std::uint32_t k = 0;
  while (cdf < u && k < n) {
    pmf *= odds * double(n - k) / double(k + 1);
    cdf += pmf;
    ++k;
  }
  return k;
}

/// The size classes of a family: D_i and the theoretical mass fractions at one t10.
struct classes {
  static constexpr int tail_classes = 40; // fine classes below the kept ones, for the fines bank

  std::vector<double> size;      // D_i, relative to the parent diameter, descending
  std::vector<double> retained;  // w_i, mass fraction of class i
  double fines;                  // mass fraction below the smallest kept class
  std::vector<double> fine_tail; // share of the fines in each further class D_{n+j} (j = 1..40),
                                 // the last entry also holding everything below D_{n+40}

  classes(const appearance::passing_curve& passing, const params& p) {
    const int n = p.kept_classes();
    double above = 1.0; // P(D_{i−1}) as a fraction, D_0 = 1
    for (int i = 1; i <= n; ++i) {
      size.push_back(std::pow(p.ratio, i));
      const double below = passing(size.back()) / 100.0;
      retained.push_back(above - below);
      above = below;
    }
    fines = above;
    for (int j = 1; j <= tail_classes; ++j) {
      const double below = j == tail_classes ? 0.0 : passing(std::pow(p.ratio, n + j)) / 100.0;
      fine_tail.push_back(fines > 0.0 ? (above - below) / fines : 0.0);
      above = below;
    }
  }

  /// Restores classes read from a file (io/families_json.hpp).
  classes(std::vector<double> s, std::vector<double> w, double f, std::vector<double> tail)
      : size(std::move(s)), retained(std::move(w)), fines(f), fine_tail(std::move(tail)) {}

  /// Expected count μ_i = w_i/D_i³.
  [[nodiscard]] double mean_count(std::size_t i) const {
    return retained[i] / (size[i] * size[i] * size[i]);
  }
};

/// The families of one t10: counts stored row by row (family f, class i at f·n_c + i), and for
/// rule::weighted each family's probability of being drawn.
class family_set {
public:
  /// `weights` empty: every family is drawn with probability 1/size(); else one weight ≥ 0 per
  /// family, drawn with probability w_f/Σw (kept as given, so a set written and read back draws
  /// the same families bit for bit).
  family_set(double t10, classes c, std::vector<std::uint32_t> counts,
             std::vector<double> weights = {})
      : t10_(t10), classes_(std::move(c)), counts_(std::move(counts)),
        weights_(std::move(weights)) {
    const std::size_t n = classes_.size.size();
    require(n > 0 && counts_.size() % n == 0, "family_set counts", double(counts_.size()),
            "a multiple of the number of classes");
    mass_loss_.resize(counts_.size() / n);
    for (std::size_t f = 0; f < mass_loss_.size(); ++f) {
      double mass = 0.0;
      for (std::size_t i = 0; i < n; ++i)
        mass += counts_[f * n + i] * cube(classes_.size[i]);
      mass_loss_[f] = 1.0 - mass;
    }
    if (weights_.empty())
      return;
    require(weights_.size() == mass_loss_.size(), "family_set weights", double(weights_.size()),
            "one per family (" + std::to_string(mass_loss_.size()) + ")");
    require(weights_.size() <= UINT32_MAX, "family_set weights", double(weights_.size()),
            "at most 2^32 − 1 weighted families");
    cumulative_.resize(weights_.size());
    double total = 0.0;
    for (std::size_t f = 0; f < weights_.size(); ++f) {
      require(std::isfinite(weights_[f]) && weights_[f] >= 0.0, "family_set weight", weights_[f],
              "finite and >= 0");
      cumulative_[f] = (total += weights_[f]);
    }
    require(std::isfinite(total) && total > 0.0, "family_set weights' sum", total,
            "finite and > 0");
    // guide_[k]: the first f with cumulative_[f] > (k/size)·total, the bound lowered by 1e-12
    // relative so that it never exceeds u·total for any u with ⌊u·n⌋ = k, whatever the rounding.
    const std::size_t families = weights_.size();
    guide_.resize(families);
    for (std::size_t k = 0, f = 0; k < families; ++k) {
      const double bound = double(k) / double(families) * total * (1.0 - 1e-12);
      while (f + 1 < families && cumulative_[f] <= bound)
        ++f;
      guide_[k] = static_cast<std::uint32_t>(f);
    }
  }

  [[nodiscard]] double t10() const noexcept { return t10_; }
  [[nodiscard]] const families::classes& size_classes() const noexcept { return classes_; }
  [[nodiscard]] std::size_t size() const noexcept { return mass_loss_.size(); }
  /// Counts c_i of family f.
  [[nodiscard]] std::span<const std::uint32_t> counts(std::size_t f) const noexcept {
    const std::size_t n = classes_.size.size();
    return {counts_.data() + f * n, n};
  }
  /// 1 − Σ c_i D_i³ of family f (Table III.1, last row); negative for a surplus.
  [[nodiscard]] double mass_loss(std::size_t f) const noexcept { return mass_loss_[f]; }
  [[nodiscard]] const std::vector<std::uint32_t>& all_counts() const noexcept { return counts_; }
  /// True if families are drawn by weight (rule::weighted), false if uniformly.
  [[nodiscard]] bool weighted() const noexcept { return !weights_.empty(); }
  /// Probability that family f is drawn.
  [[nodiscard]] double weight(std::size_t f) const noexcept {
    return weights_.empty() ? 1.0 / double(size()) : weights_[f] / cumulative_.back();
  }
  /// The weights as given (empty when families are drawn uniformly).
  [[nodiscard]] const std::vector<double>& weights() const noexcept { return weights_; }

  /// The family for a uniform number u in [0, 1): ⌊u·size⌋, or by inversion of the cumulative
  /// weights, the first f with Σ_{g ≤ f} w_g > u·Σw (what a binary search would give), found from
  /// a guide table (Chen & Asau's cutpoints: start at the first f past (k/size)·Σw, k = ⌊u·size⌋,
  /// and step on; about two comparisons on average, so a draw costs two loads, not log₂ size).
  [[nodiscard]] std::size_t draw(double u) const noexcept {
    const std::size_t n = size();
    const auto k = std::min(static_cast<std::size_t>(u * double(n)), n - 1);
    if (cumulative_.empty())
      return k;
    const double x = u * cumulative_.back();
    std::size_t f = guide_[k];
    while (f + 1 < n && cumulative_[f] <= x)
      ++f;
    return f;
  }

private:
  static double cube(double x) { return x * x * x; }

  double t10_;
  families::classes classes_;
  std::vector<std::uint32_t> counts_;
  std::vector<double> mass_loss_;
  std::vector<double> weights_;      // as given, empty for uniform draws
  std::vector<double> cumulative_;   // Σ_{g ≤ f} w_g
  std::vector<std::uint32_t> guide_; // see draw()
};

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

namespace detail {
/// The binomial counts of one family (SPEC §7): c_i ~ Binomial(N_i, μ_i/N_i), N_i = max(10,
/// ⌈2μ_i⌉).
struct family_sampler {
  std::vector<std::uint32_t> trials;
  std::vector<double> probability;
  std::vector<double> mass; // D_i³
  std::vector<double> mu;   // μ_i
  double theory = 0.0;      // Σ w_i: theoretical relative mass of one family

  explicit family_sampler(const classes& c) {
    for (std::size_t i = 0; i < c.size.size(); ++i) {
      mu.push_back(c.mean_count(i));
      trials.push_back(
          std::max<std::uint32_t>(10, static_cast<std::uint32_t>(std::ceil(2.0 * mu.back()))));
      probability.push_back(mu.back() / trials.back());
      mass.push_back(c.size[i] * c.size[i] * c.size[i]);
      theory += c.retained[i];
    }
  }

  /// Draws one family into `out` (n counts) and adds its relative mass Σ c_i D_i³ to `m`.
  void draw(std::uint32_t* out, random::stream& rng, double& m) const {
    for (std::size_t i = 0; i < trials.size(); ++i) {
      out[i] = binomial(trials[i], probability[i], rng.uniform());
      m += out[i] * mass[i];
    }
  }
};
} // namespace detail

/// rule::weighted: whether a single family of relative mass m = Σ c_i D_i³ is kept. Its window is
/// [Σw_i − h, Σw_i + h], h = max(tol·Σw_i, D_n³) (at least one fragment of the finest class, else
/// at large t10, where Σw_i is small, the window is narrower than the finest fragment and no
/// sample of families can meet the means). A family whose largest fragment alone reaches the
/// window's half (D_top³ > (Σw_i − h)/2) is kept with any mass up to its parent's, [Σw_i − h,
/// max(1, Σw_i + h)]: in the first window it could hold little else, such families would be too
/// rare among those drawn, and the μ_i of its class could not be met. `mass` holds D_i³.
[[nodiscard]] inline bool within_family_window(std::span<const std::uint32_t> c,
                                               std::span<const double> mass, double m,
                                               double theory, double tolerance) noexcept {
  double top = 0.0; // D_top³ of the largest fragment
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i] > 0) {
      top = mass[i];
      break;
    }
  const double half = std::max(tolerance * theory, mass.back());
  const double upper = top > 0.5 * (theory - half) ? std::max(1.0, theory + half) : theory + half;
  return m >= theory - half && m <= upper;
}

/// Draws `count` families for one t10 (SPEC §7) from `rng` by the rule of `p`. rule::batch: the
/// SPEC's batches; throws convergence_error after params::max_batches rejected batches.
/// rule::weighted: single families in their window (within_family_window) with weights from
/// max_entropy_weights; while those do not converge, or their effective_count is below
/// params::min_effective_fraction·count, the set is doubled (more families from the same stream)
/// up to params::max_families (then convergence_error if they do not converge); so a set may hold
/// more than `count` families.
[[nodiscard]] inline family_set generate(double t10, const appearance::passing_curve& passing,
                                         const params& p, std::size_t count, random::stream& rng) {
  p.validate();
  classes c(passing, p);
  const std::size_t n = c.size.size();
  const detail::family_sampler sampler(c);
  std::vector<std::uint32_t> counts;
  if (p.rule == rule::weighted) {
    std::size_t target = std::min(count, p.max_families);
    counts.reserve(target * n);
    std::vector<std::uint32_t> drawn(n);
    for (;;) {
      for (int rejected = 0; counts.size() < target * n;) {
        double mass = 0.0;
        sampler.draw(drawn.data(), rng, mass);
        if (within_family_window(drawn, sampler.mass, mass, sampler.theory, p.batch_tolerance)) {
          counts.insert(counts.end(), drawn.begin(), drawn.end());
          rejected = 0;
        } else if (++rejected == p.max_batches) {
          throw convergence_error(
              "families::generate (rule weighted): " + std::to_string(p.max_batches) +
              " families in a row rejected (outside their mass window, "
              "batch_tolerance = " +
              std::to_string(p.batch_tolerance) + ") at t10 = " + std::to_string(t10) + " %");
        }
      }
      auto w = max_entropy_weights(counts, sampler.mu, p.weight_tolerance, p.weight_iterations);
      if (w && (target >= p.max_families ||
                effective_count(*w) >= p.min_effective_fraction * double(count)))
        return family_set(t10, std::move(c), std::move(counts), std::move(*w));
      if (!w && target >= p.max_families)
        throw convergence_error(
            "families::generate (rule weighted): max_families = " + std::to_string(p.max_families) +
            " families do not reach the class means mu_i (weight_tolerance = " +
            std::to_string(p.weight_tolerance) + ", weight_iterations = " +
            std::to_string(p.weight_iterations) + ") at t10 = " + std::to_string(t10) + " %");
      target = std::min(2 * target, p.max_families);
    }
  }
  const auto batch = static_cast<std::size_t>(p.batch_size);
  counts.reserve((count + batch) * n);
  std::vector<std::uint32_t> drawn(batch * n);
  for (int rejected = 0; counts.size() < count * n;) {
    if (rejected == p.max_batches)
      throw convergence_error("families::generate: " + std::to_string(p.max_batches) +
                              " batches rejected (outside ±" + std::to_string(p.batch_tolerance) +
                              " of the theoretical mass) at t10 = " + std::to_string(t10) + " %");
    double mass = 0.0;
    for (std::size_t f = 0; f < batch; ++f)
      sampler.draw(drawn.data() + f * n, rng, mass);
    const double target = double(batch) * sampler.theory;
    if (std::abs(mass - target) <= p.batch_tolerance * target)
      counts.insert(counts.end(), drawn.begin(), drawn.end());
    else
      ++rejected;
  }
  counts.resize(count * n);
  return family_set(t10, std::move(c), std::move(counts));
}

/// How a table picks the family set for a t10 between grid values.
enum class selection { nearest, stochastic_rounding };

struct table_params {
  double t10_step = 1.0;      // %, grid spacing: t10 = step, 2·step, ... ≤ t10_max
  double t10_max = 0.0;       // %, 0: ⌊A⌋ of the material
  std::size_t families = 100; // families per grid value
  selection select = selection::nearest;

  void validate() const {
    require(std::isfinite(t10_step) && t10_step > 0.0 && t10_step <= 100.0, "family_table.t10_step",
            t10_step, "in (0, 100] (%)");
    require(std::isfinite(t10_max) && t10_max >= 0.0 && t10_max <= 100.0, "family_table.t10_max",
            t10_max, "in [0, 100] (%)");
    require(families >= 1, "family_table.families", double(families), ">= 1");
  }
};

/// A family_set per t10 grid value, built once per material (and min size), then only read.
class family_table {
public:
  /// Builds the grid t10 = step, 2·step, ..., t10_max (⌊A⌋ when t10_max = 0) from a seed.
  family_table(const appearance::incomplete_beta& appearance, double A, const params& p,
               const table_params& tp, std::uint64_t seed)
      : params_(p), table_params_(tp) {
    p.validate();
    tp.validate();
    const double top = tp.t10_max > 0.0 ? tp.t10_max : std::floor(A);
    const auto points = static_cast<std::size_t>(std::floor(top / tp.t10_step + 1e-9));
    require(points >= 1, "family_table.t10_max", top, ">= t10_step");
    for (std::size_t k = 1; k <= points; ++k) {
      const double t10 = double(k) * tp.t10_step;
      random::stream rng(seed, k, 0); // one stream per grid value: sets do not depend on others
      sets_.push_back(generate(t10, appearance.passing(t10), p, tp.families, rng));
    }
  }

  /// A table from family sets read back (io/families_json.hpp); sets in ascending t10 on the grid.
  family_table(const params& p, const table_params& tp, std::vector<family_set> sets)
      : params_(p), table_params_(tp), sets_(std::move(sets)) {
    p.validate();
    tp.validate();
    require(!sets_.empty(), "family_table sets", 0.0, "at least one family set");
  }

  [[nodiscard]] const params& parameters() const noexcept { return params_; }
  [[nodiscard]] const table_params& grid() const noexcept { return table_params_; }
  [[nodiscard]] const std::vector<family_set>& sets() const noexcept { return sets_; }

  /// One family for a breakage of intensity t10 (%), by the table's selection rule, from `rng`.
  struct choice {
    const family_set* set;
    std::size_t family;
  };
  [[nodiscard]] choice select(double t10, random::stream& rng) const noexcept {
    // Fractional grid index; a non-finite t10 (never from the model) takes the first set.
    const double position = std::isfinite(t10) ? t10 / table_params_.t10_step - 1.0 : 0.0;
    const double last = double(sets_.size() - 1);
    double index = std::clamp(std::round(position), 0.0, last);
    if (table_params_.select == selection::stochastic_rounding) {
      const double below = std::clamp(std::floor(position), 0.0, last);
      const double frac = std::clamp(position - below, 0.0, 1.0);
      index = std::min(last, below + (rng.uniform() < frac ? 1.0 : 0.0));
    }
    const auto& set = sets_[static_cast<std::size_t>(index)];
    return {&set, set.draw(rng.uniform())};
  }

private:
  params params_;
  table_params table_params_;
  std::vector<family_set> sets_;
};

} // namespace dembreak::families
