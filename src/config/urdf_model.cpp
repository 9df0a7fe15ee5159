#include "seactl/config/urdf_model.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <sstream>
#include <string_view>
#include <vector>

#include "seactl/config/config_error.h"
#include "seactl/config/config_trace.h"
#include "seactl/config/input_file.h"

namespace seactl::config {
namespace {

constexpr int kMaxUrdfDepth = 64;

/// A strict, linear-time scan of a URDF's markup before urdfdom's XML parser (TinyXML) reads it.
/// TinyXML recurses once per nested element: a deep file overflows its stack (and takes
/// quadratic time first). The scan finds the nesting as TinyXML will see it, so it must tokenize
/// as TinyXML does: an element's start tag ends at the first '>' outside its quoted attribute
/// values (`<x a="/>">` opens an element), a comment at the first "-->", a CDATA section at the
/// first "]]>", a declaration '<!...' or processing instruction '<?...' at the first '>'. Where
/// TinyXML and XML disagree (a '>' inside a '<!DOCTYPE' literal, an internal DTD subset, a '>'
/// inside a processing instruction, unquoted attribute values), or the markup is not well formed
/// (mismatched or stray closing tags), the file is refused: every file the scan accepts has the
/// same element structure for both, so its depth is the depth TinyXML will recurse to. The input
/// is valid UTF-8 without NUL bytes (read_input_file checks it), so TinyXML's multi-byte reads
/// never skip a quote or a '<'. Each byte is looked at a bounded number of times.
class XmlDepthScan {
 public:
  XmlDepthScan(const std::string& text, std::string label) : s_(text), label_(std::move(label)) {}

  /// Whether the elements nest deeper than kMaxUrdfDepth (the scan stops there); malformed
  /// markup is a ConfigError naming the file, line and column.
  bool too_deep() {
    std::vector<std::string_view> open;  // names of the open elements, at most kMaxUrdfDepth + 1
    std::size_t i = 0;
    while ((i = s_.find('<', i)) != std::string::npos) {
      if (starts(i, "<!--")) {
        i = end_of(i, 4, "-->", "a comment '<!--'");
      } else if (starts(i, "<![CDATA[")) {
        i = end_of(i, 9, "]]>", "a CDATA section '<![CDATA['");
      } else if (starts(i, "<!DOCTYPE")) {
        i = doctype_end(i);
      } else if (starts(i, "<!")) {
        fail(i, "expected '<!--', '<![CDATA[' or '<!DOCTYPE' after '<!'");
      } else if (starts(i, "<?")) {
        i = processing_instruction_end(i);
      } else if (starts(i, "</")) {
        const std::size_t n1 = name_end(i + 2);
        if (n1 == i + 2) fail(i, "expected an element name after '</'");
        const std::string_view name(s_.data() + i + 2, n1 - i - 2);
        if (open.empty())
          fail(i, "a closing tag '</" + std::string(name) + ">' with no element open");
        if (name != open.back()) {
          fail(i, "expected '</" + std::string(open.back()) + ">', got '</" + std::string(name) +
                      ">'");
        }
        const std::size_t k = skip_space(n1);
        if (k >= s_.size() || s_[k] != '>') fail(k, "expected '>' to end the closing tag");
        open.pop_back();
        i = k + 1;
      } else {
        bool opens = false;
        i = start_tag_end(i, opens);
        if (opens) {
          open.emplace_back(s_.data() + i0_ + 1, name_end(i0_ + 1) - i0_ - 1);
          if (static_cast<int>(open.size()) > kMaxUrdfDepth) {
            where_ = i0_;
            return true;
          }
        }
      }
    }
    if (!open.empty()) {
      fail(s_.size(), "expected '</" + std::string(open.back()) + ">' before the end of the file");
    }
    return false;
  }

  /// "line L, column C" of the byte offset where the scan stopped past the limit.
  std::string where() const { return line_column(where_); }

 private:
  static bool space(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
  }
  // TinyXML's names: a letter, '_' or a multi-byte UTF-8 character, then also digits, '-', '.'
  // and ':'.
  static bool name_start(char c) {
    const auto u = static_cast<unsigned char>(c);
    return (u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || u == '_' || u >= 0x80;
  }
  static bool name_char(char c) {
    return name_start(c) || (c >= '0' && c <= '9') || c == '-' || c == '.' || c == ':';
  }
  bool starts(std::size_t i, std::string_view w) const { return s_.compare(i, w.size(), w) == 0; }
  std::size_t skip_space(std::size_t i) const {
    while (i < s_.size() && space(s_[i])) ++i;
    return i;
  }
  std::size_t name_end(std::size_t i) const {
    if (i >= s_.size() || !name_start(s_[i])) return i;
    while (i < s_.size() && name_char(s_[i])) ++i;
    return i;
  }
  std::string line_column(std::size_t at) const {
    at = std::min(at, s_.size());
    const auto line =
        1 + std::count(s_.begin(), s_.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    const std::size_t nl = at == 0 ? std::string::npos : s_.rfind('\n', at - 1);
    const std::size_t column = 1 + (nl == std::string::npos ? at : at - nl - 1);
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
  }
  [[noreturn]] void fail(std::size_t at, const std::string& problem) const {
    throw ConfigError(label_, "", "not a valid URDF (" + line_column(at) + "): " + problem);
  }
  /// Past the first `close` after the `skip` bytes of the construct at i.
  std::size_t end_of(std::size_t i, std::size_t skip, std::string_view close,
                     const std::string& what) const {
    const std::size_t e = s_.find(close, i + skip);
    if (e == std::string::npos) fail(i, what + " never ends (no '" + std::string(close) + "')");
    return e + close.size();
  }
  /// TinyXML ends '<!DOCTYPE' at its first '>': that must be where XML ends it too.
  std::size_t doctype_end(std::size_t i) const {
    char quote = 0;
    for (std::size_t k = i + 9; k < s_.size(); ++k) {
      const char c = s_[k];
      if (quote) {
        if (c == quote) quote = 0;
        if (c == '>')
          fail(k, "a '>' inside a quoted literal of '<!DOCTYPE' (the parser ends it there)");
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '[' || c == '<') {
        fail(k, "'<!DOCTYPE' with an internal subset '[...]' (not supported)");
      } else if (c == '>') {
        return k + 1;
      }
    }
    fail(i, "'<!DOCTYPE' never ends (no '>')");
  }
  /// TinyXML ends an instruction at its first '>' (the XML declaration at the first '>' outside
  /// its quoted values): that must be its "?>". The declaration's values are plain words.
  std::size_t processing_instruction_end(std::size_t i) const {
    std::string head = s_.substr(i, 5);
    for (char& c : head) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (head == "<?xml") {
      std::size_t k = i + 5;
      for (;;) {
        const std::size_t after_space = skip_space(k);
        if (starts(after_space, "?>")) return after_space + 2;
        const std::size_t n1 = name_end(after_space);
        if (after_space == k || n1 == after_space) {
          fail(after_space, "expected an XML declaration such as <?xml version=\"1.0\"?>");
        }
        k = skip_space(n1);
        if (k >= s_.size() || s_[k] != '=') fail(k, "expected '=' in the XML declaration");
        k = skip_space(k + 1);
        if (k >= s_.size() || (s_[k] != '"' && s_[k] != '\'')) {
          fail(k, "expected a quoted value in the XML declaration");
        }
        const char quote = s_[k];
        std::size_t v = k + 1;
        while (v < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[v])) || s_[v] == '.' ||
                                 s_[v] == '_' || s_[v] == '-' || s_[v] == ':')) {
          ++v;
        }
        if (v >= s_.size() || s_[v] != quote) {
          fail(v,
               "expected a plain word (letters, digits, '.', '_', '-', ':') as a value of the "
               "XML declaration");
        }
        k = v + 1;
      }
    }
    for (std::size_t k = i + 2; k < s_.size(); ++k) {
      if (s_[k] == '<') fail(k, "a '<' inside a processing instruction '<?'");
      if (s_[k] == '>') {
        if (k < i + 3 || s_[k - 1] != '?') {
          fail(k, "a '>' inside a processing instruction '<?' (the parser ends it there)");
        }
        return k + 1;
      }
    }
    fail(i, "a processing instruction '<?' never ends (no '?>')");
  }
  /// Past the start tag at i; `opens` says whether it is an opening tag (not `<x/>`).
  std::size_t start_tag_end(std::size_t i, bool& opens) {
    i0_ = i;
    const std::size_t n1 = name_end(i + 1);
    if (n1 == i + 1) {
      fail(i, "expected an element name, '/', '!' or '?' after '<' (a '<' in text is '&lt;')");
    }
    const std::string tag(s_, i + 1, n1 - i - 1);
    std::size_t k = n1;
    for (;;) {
      k = skip_space(k);
      if (k >= s_.size()) fail(i, "the tag <" + tag + " never ends");
      if (s_[k] == '>') {
        opens = true;
        return k + 1;
      }
      if (s_[k] == '/') {
        if (k + 1 >= s_.size() || s_[k + 1] != '>') fail(k, "expected '/>' in the tag <" + tag);
        opens = false;
        return k + 2;
      }
      const std::size_t a1 = name_end(k);
      if (a1 == k) fail(k, "expected an attribute name, '>' or '/>' in the tag <" + tag);
      const std::string attribute(s_, k, a1 - k);
      k = skip_space(a1);
      if (k >= s_.size() || s_[k] != '=')
        fail(k, "expected '=' after attribute '" + attribute + "'");
      k = skip_space(k + 1);
      if (k >= s_.size() || (s_[k] != '"' && s_[k] != '\'')) {
        fail(k, "expected a quoted value (\"...\" or '...') of attribute '" + attribute + "'");
      }
      const std::size_t close = s_.find(s_[k], k + 1);
      if (close == std::string::npos) {
        fail(k, "the value of attribute '" + attribute + "' never ends (no closing quote)");
      }
      const auto lt = std::find(s_.begin() + static_cast<std::ptrdiff_t>(k + 1),
                                s_.begin() + static_cast<std::ptrdiff_t>(close), '<');
      if (lt != s_.begin() + static_cast<std::ptrdiff_t>(close)) {
        fail(static_cast<std::size_t>(lt - s_.begin()),
             "a '<' inside the value of attribute '" + attribute + "' (write '&lt;')");
      }
      k = close + 1;
    }
  }

  const std::string& s_;
  std::string label_;
  std::size_t i0_ = 0;     // the start tag being read
  std::size_t where_ = 0;  // where the depth went past the limit
};

}  // namespace

UrdfJoint load_urdf_joint(const std::filesystem::path& file, const std::string& joint_name) {
  const std::string label = file.lexically_normal().string();
  const std::string text = read_input_file(file, "URDF file");
  // The XML parser recurses per element: a deeply nested file would overflow its stack. A
  // robot's URDF nests a handful of levels; refuse anything beyond kMaxUrdfDepth before parsing.
  XmlDepthScan scan(text, label);
  if (scan.too_deep()) {
    throw ConfigError(label, "",
                      "expected XML nested at most " + std::to_string(kMaxUrdfDepth) +
                          " elements deep, got more (" + scan.where() + ")");
  }
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  if (!model) throw ConfigError(label, "", "not a valid URDF (urdfdom could not parse it)");

  const urdf::JointConstSharedPtr joint = model->getJoint(joint_name);
  const std::string where = "joint[@name='" + joint_name + "']";
  if (!joint) throw ConfigError(label, where, "missing: the URDF has no joint of that name");
  if (joint->type != urdf::Joint::REVOLUTE) {
    throw ConfigError(label, where, "expected a revolute joint (with position limits)");
  }
  if (!joint->limits) throw ConfigError(label, where + "/limit", "missing (required)");
  UrdfJoint out;
  out.name = joint_name;
  out.lower = joint->limits->lower;
  out.upper = joint->limits->upper;
  out.effort = joint->limits->effort;
  out.velocity = joint->limits->velocity;
  // Two-sided: a limit of 1e300 would switch the supervisor's checks off.
  const double turn = 2.0 * 3.14159265358979323846;
  if (!(out.lower < out.upper) || !(out.lower >= -turn) || !(out.upper <= turn)) {
    throw ConfigError(label, where + "/limit",
                      "expected -2 pi <= lower < upper <= 2 pi [rad], got lower " +
                          std::to_string(out.lower) + ", upper " + std::to_string(out.upper));
  }
  if (!(out.effort > 0.0 && out.effort <= 1e4) || !(out.velocity > 0.0 && out.velocity <= 1e3)) {
    throw ConfigError(label, where + "/limit",
                      "expected an effort in (0, 1e4] N m and a velocity in (0, 1e3] rad/s");
  }
  // check-config --print: the URDF's limits are what the supervisor holds the rig to.
  const auto record = [&](const std::string& key, double v, const char* unit) {
    std::ostringstream os;
    os.precision(12);
    os << v;
    ConfigTrace::record({label, where + "/limit@" + key, os.str(), unit, false});
  };
  record("lower", out.lower, "rad");
  record("upper", out.upper, "rad");
  record("effort", out.effort, "N m");
  record("velocity", out.velocity, "rad/s");
  out.axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z);
  if (!(out.axis.norm() > 0.0))
    throw ConfigError(label, where + "/axis", "expected a non-zero axis");
  out.axis.normalize();

  out.child_link = joint->child_link_name;
  const urdf::LinkConstSharedPtr link = model->getLink(out.child_link);
  const std::string link_where = "link[@name='" + out.child_link + "']";
  if (!link) throw ConfigError(label, link_where, "missing: the joint's child link is not defined");
  if (!link->inertial) {
    throw ConfigError(label, link_where + "/inertial", "missing: the link has no inertia");
  }
  const urdf::Inertial& in_l = *link->inertial;
  Eigen::Matrix3d ic;
  ic << in_l.ixx, in_l.ixy, in_l.ixz, in_l.ixy, in_l.iyy, in_l.iyz, in_l.ixz, in_l.iyz, in_l.izz;
  if (!(in_l.mass > 0.0 && in_l.mass <= 1e4)) {
    throw ConfigError(label, link_where + "/inertial/mass", "expected a mass in (0, 1e4] kg");
  }
  // A physical inertia tensor is symmetric positive definite (and its principal moments obey
  // the triangle inequality: no one exceeds the sum of the other two).
  if (!ic.allFinite()) {
    throw ConfigError(label, link_where + "/inertial/inertia", "expected finite entries");
  }
  const Eigen::Vector3d principal =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(ic).eigenvalues();
  if (!(principal.minCoeff() > 0.0) ||
      principal.maxCoeff() > principal.sum() - principal.maxCoeff() + 1e-12 * principal.sum()) {
    throw ConfigError(label, link_where + "/inertial/inertia",
                      "expected a positive definite tensor whose principal moments obey the "
                      "triangle inequality");
  }
  double qx, qy, qz, qw;
  in_l.origin.rotation.getQuaternion(qx, qy, qz, qw);
  const Eigen::Matrix3d r = Eigen::Quaterniond(qw, qx, qy, qz).toRotationMatrix();
  const Eigen::Vector3d c(in_l.origin.position.x, in_l.origin.position.y, in_l.origin.position.z);
  // Inertia about the joint origin in the link frame (parallel-axis theorem), then about the axis.
  const Eigen::Matrix3d i_origin =
      r * ic * r.transpose() +
      in_l.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
  out.child_mass = in_l.mass;
  out.child_axis_inertia = out.axis.dot(i_origin * out.axis);
  if (!(out.child_axis_inertia > 0.0)) {
    throw ConfigError(label, link_where + "/inertial",
                      "expected a positive inertia about the joint axis");
  }
  return out;
}

}  // namespace seactl::config
