#include "seactl/config/discrete_filter_file.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "seactl/config/config_node.h"
#include "seactl/config/number_text.h"
#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/control/discrete_filter.h"

namespace seactl::config {
namespace {

// M_u: a motor speed, at most the fastest of the drive class (platform.yaml's max_speed range).
const Range kOutputLimit = Range::positive_up_to(1e4, "rad/s, at most 1e4 (95,000 rpm)");
/// Every coefficient of a controller, continuous or discrete, is bounded: 1e60 is s^12 with
/// all 12 poles at 1e5 rad/s, far beyond any force loop sampled at 1 kHz; 1e308 (issue 22)
/// overflowed the realization's balancing and hung it.
const Range kCoefficientRange = Range::closed(-1e60, 1e60, "");

}  // namespace

ContinuousControllerFile load_continuous_controller(const std::filesystem::path& file) {
  const Node root = Node::load_file(file);
  root.expect_keys({"name", "plant", "continuous", "output_limit"});
  ContinuousControllerFile c;
  c.name = root.string("name");
  c.plant = root.string("plant");
  const Node ct = root.at("continuous");
  ct.expect_keys({"num", "den"});
  c.tf.num = ct.numbers("num", 0, kCoefficientRange);
  c.tf.den = ct.numbers("den", 0, kCoefficientRange);
  if (c.tf.den.front() == 0.0) ct.at("den")[0].fail_expected("a non-zero leading coefficient");
  if (c.tf.num.size() > c.tf.den.size()) {
    ct.at("num").fail_expected("a proper controller (numerator degree <= denominator degree)");
  }
  if (c.tf.den.size() - 1 > static_cast<std::size_t>(DiscreteFilter::kMaxOrder)) {
    ct.at("den").fail_expected("order <= " + std::to_string(DiscreteFilter::kMaxOrder));
  }
  c.output_limit = root.number("output_limit", kOutputLimit);
  // The realization the discretization starts from: coefficients whose ratios overflow (or a
  // realization that does) are refused here, with the file named.
  try {
    const StateSpace ss = realize(c.tf);
    static_cast<void>(ss);
  } catch (const std::invalid_argument& e) {
    ct.fail(std::string("cannot be realized: ") + e.what());
  }
  return c;
}

std::string continuous_controller_hash(const ContinuousControllerFile& c) {
  InputsHash h;
  h.add(c.name);
  h.add(c.plant);
  for (double v : c.tf.num) h.add(v);
  h.add(std::string("/"));
  for (double v : c.tf.den) h.add(v);
  h.add(c.output_limit);
  return hash_string(h.value());
}

namespace {

/// The digest of what the runtime takes from a filter file: every number and word, in order.
std::string filter_content_hash(const std::string& name, const std::string& source,
                                const std::string& source_hash, double ts, double limit,
                                const StateSpace& d) {
  InputsHash h;
  h.add(std::string("discrete_filter"));
  h.add(name);
  h.add(source);
  h.add(source_hash);
  h.add(ts);
  h.add(limit);
  h.add(Eigen::MatrixXd(d.a));
  h.add(Eigen::MatrixXd(d.b));
  h.add(Eigen::MatrixXd(d.c));
  h.add(d.d);
  return hash_string(h.value());
}

}  // namespace

std::string discrete_filter_yaml(const ContinuousControllerFile& c, const std::string& source,
                                 const StateSpace& d, double ts) {
  std::ostringstream os;
  os << "# Discrete H-infinity force filter, written by `seactl design hinf --c2d` from the\n"
     << "# continuous controller '" << c.name << "' (design plant: " << c.plant << ") by exact\n"
     << "# zero-order hold in double precision on a balanced realization. Force error [N] in,\n"
     << "# motor velocity command [rad/s] out. Do not edit: the runtime checks the digest of\n"
     << "# this content and that the source file still has the hash recorded here.\n";
  const std::string source_hash = continuous_controller_hash(c);
  os << "kind: discrete_filter\nname: " << c.name << "\n";
  os << "content_hash: \""
     << filter_content_hash(c.name, source, source_hash, ts, c.output_limit, d) << "\"\n";
  os << "source: " << source << "\n";
  os << "source_hash: \"" << source_hash << "\"\n";
  os << "sample_time: " << exact_text(ts) << "\n";
  os << "output_limit: " << exact_text(c.output_limit) << "\n";
  os << "a:\n";
  for (Eigen::Index i = 0; i < d.a.rows(); ++i) {
    os << "  - [";
    for (Eigen::Index j = 0; j < d.a.cols(); ++j) os << (j ? ", " : "") << exact_text(d.a(i, j));
    os << "]\n";
  }
  os << "b: [";
  for (Eigen::Index i = 0; i < d.b.size(); ++i) os << (i ? ", " : "") << exact_text(d.b(i));
  os << "]\nc: [";
  for (Eigen::Index i = 0; i < d.c.size(); ++i) os << (i ? ", " : "") << exact_text(d.c(i));
  os << "]\nd: " << exact_text(d.d) << "\n";
  return os.str();
}

DiscreteFilterFile load_discrete_filter(const std::filesystem::path& file, double ts) {
  const Node root = Node::load_file(file);
  root.expect_keys({"kind", "name", "content_hash", "source", "source_hash", "sample_time",
                    "output_limit", "a", "b", "c", "d"});
  root.choice("kind", {"discrete_filter"});
  DiscreteFilterFile f;
  f.name = root.string("name");
  f.source_hash = root.string("source_hash");
  f.sample_time = root.number("sample_time", Range::closed(1e-5, 0.1, "s, as platform.yaml's"));
  if (std::abs(f.sample_time - ts) > 1e-12) {
    root.at("sample_time")
        .fail_expected(exact_text(ts) +
                       " s, the loop's sample time (re-run seactl design hinf --c2d)");
  }
  f.output_limit = root.number("output_limit", kOutputLimit);
  const std::vector<double> b = root.numbers("b", 0, kCoefficientRange);
  const auto n = static_cast<Eigen::Index>(b.size());
  if (n > DiscreteFilter::kMaxOrder) {
    root.at("b").fail_expected("order <= " + std::to_string(DiscreteFilter::kMaxOrder));
  }
  f.model.a = root.matrix("a", n, n, kCoefficientRange);
  f.model.b = Eigen::Map<const Eigen::VectorXd>(b.data(), n);
  const std::vector<double> c = root.numbers("c", static_cast<std::size_t>(n), kCoefficientRange);
  f.model.c = Eigen::Map<const Eigen::RowVectorXd>(c.data(), n);
  f.model.d = root.number("d", kCoefficientRange);
  // A filter that is not stable on its own (beyond a pure integrator at z = 1) is a bad file.
  const Eigen::VectorXcd eig = f.model.a.eigenvalues();
  for (Eigen::Index i = 0; i < eig.size(); ++i) {
    if (std::abs(eig(i)) > 1.0 + 1e-9) {
      root.at("a").fail_expected("a filter with every pole in |z| <= 1");
    }
  }
  // The runtime filter's own checks (a positive low-frequency gain, which its anti-windup
  // needs), here, so that a file the loop cannot run is refused at load with its name.
  try {
    const DiscreteFilter check(f.model, f.output_limit);
  } catch (const std::invalid_argument& e) {
    root.fail(std::string(e.what()) + " (re-run seactl design hinf --c2d)");
  }
  // Last: the file is what the design wrote, and its source has not changed since.
  const std::string source = root.string("source");
  const std::string digest =
      filter_content_hash(f.name, source, f.source_hash, f.sample_time, f.output_limit, f.model);
  if (root.string("content_hash") != digest) {
    root.at("content_hash")
        .fail(
            "the filter was edited after `seactl design hinf --c2d` wrote it (its content "
            "digest is " +
            digest + "): discretize again rather than editing it");
  }
  f.source_file = root.path("source");
  const ContinuousControllerFile src = load_continuous_controller(f.source_file);
  if (continuous_controller_hash(src) != f.source_hash) {
    root.at("source_hash")
        .fail("the source controller " + root.path("source").lexically_normal().string() +
              " is not the one this filter was made from (its hash is " +
              continuous_controller_hash(src) + "): run `seactl design hinf --c2d` again");
  }
  return f;
}

}  // namespace seactl::config
