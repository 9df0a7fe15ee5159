#pragma once

namespace seactl {

/// The virtual wall near the edges of a prescribed range of motion [lower, upper] (issue 22,
/// item 2): within `margin` of an edge, a restoring torque whose stiffness rises linearly from
/// zero where the margin begins to `stiffness` at the edge,
///   k(d) = K_w d / m,   tau_w(d) = -K_w d^2 / (2 m)   for a penetration 0 <= d <= m,
/// and on past the edge with the edge's stiffness, tau_w = -K_w (m / 2 + (d - m)). The torque
/// and its slope are continuous everywhere (zero, with zero slope, where the margin begins), so
/// the wall adds no step to the force reference: the patient feels it grow before the
/// supervisor's hard stop at the edge. Pure arithmetic: real-time safe.
struct VirtualWallParams {
  double lower = 0.0;      ///< the range of motion's lower edge [rad]
  double upper = 0.0;      ///< its upper edge [rad]
  double margin = 0.0;     ///< m [rad]: the wall begins this far inside each edge (0: no wall)
  double stiffness = 0.0;  ///< K_w [N m/rad] at the edge
};

class VirtualWall {
 public:
  VirtualWall() = default;
  explicit VirtualWall(const VirtualWallParams& p) : p_(p) {}

  /// The wall's torque on the ankle at `angle` [N m]: positive below the lower edge's margin
  /// (pushing up), negative above the upper one's, zero between.
  double torque(double angle) const noexcept;
  /// Its local stiffness -d tau_w / d phi [N m/rad] (0 outside the margins).
  double stiffness_at(double angle) const noexcept;
  /// The torque at an edge, K_w m / 2 [N m]: the most the wall pushes within the range.
  double edge_torque() const noexcept { return 0.5 * p_.stiffness * p_.margin; }
  bool active() const noexcept { return p_.margin > 0.0 && p_.stiffness > 0.0; }
  const VirtualWallParams& params() const noexcept { return p_; }

 private:
  /// How far `angle` is into a margin (>= 0), and on which side (+1 upper, -1 lower, 0 none).
  double penetration(double angle, double& side) const noexcept;

  VirtualWallParams p_;
};

}  // namespace seactl
