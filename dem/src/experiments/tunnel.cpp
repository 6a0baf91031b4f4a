// Packed rock beds with self-supporting tunnels (Coetzee & Nel 2014, sec. 5): a bed is built in
// the 300 mm box (400 mm for tubes over 60 mm) and a tunnel made in it, horizontal or vertical,
// in one of two ways:
//   tube removal: a tube (here a smooth two-sided cylinder wall) stands in the box while the bed is
//     poured around it, and is then pulled out along its axis at 0.5 m/s; a horizontal tube's
//     centre is 100 mm above the floor, a vertical one stands at the box's centre;
//   excavation: the clumps whose centres lie in a zone are removed; the zone is 100 mm high
//     from the floor (horizontal) or a square column (vertical), 15 mm wide at first and 15 mm
//     wider at each step.
// Beds: real (the library's sizes), scaled (every clump x 3.2), layered (horizontal only: real,
// scaled and real layers of 100 mm, the tube directly beneath the middle layer) and annular
// (vertical tubes only: the scaled clumps settle in an annulus between the tube and an outer
// tube, the real ones outside; the outer tube is pulled up before the tube).
// The lab judged visibility through the tunnel by eye. Ours is a number: the free fraction of
// the tunnel's cross-section seen along its axis through the whole bed (the points of the
// cross-section no sphere's projection covers), classed full, partial or zero by named
// thresholds. Collapsed clumps are those with a sphere centre inside the tunnel's space; as in
// the lab they are then removed, the bed settles, and the tunnel is judged again.
#include <cmath>

#include "dem/dem_error.h"
#include "dem/tunnel_visibility.h"
#include "lab.h"

namespace dem::lab {

namespace {

constexpr double kBox_m = 0.30, kBoxLarge_m = 0.40;  // the larger box for tubes over 60 mm
constexpr double kBedHeight_m = 0.30;
constexpr double kTubeCentre_m = 0.10;  // a horizontal tube's axis above the floor
constexpr double kWithdraw_m_s = 0.5;
constexpr double kScaled = 3.2;
constexpr double kLayer_m = 0.10;
constexpr double kZoneHeight_m = 0.10, kZoneStep_m = 0.015;
constexpr double kSolidFraction = 0.5;  // to size a pour
// Visibility classes from the free fraction of the cross-section: full when nine tenths of it
// are open (the tunnel as made, give or take a protruding corner), zero when less than a tenth
// is (at most glints of light through it), partial between.
constexpr double kFullFrom = 0.9, kPartialFrom = 0.1;
// A clump has collapsed into the tunnel when it reaches in across the edge deeper than this
// fraction of the tunnel's width: a chord a quarter of a disc's diameter in cuts off a fifth of
// it ((theta - sin theta) / 2 pi, theta = 120 deg), twice the tenth the full class allows.
constexpr double kCollapseDepthFraction = 0.25;

struct Setup {
  std::string bed = "real", method = "tube", axis = "horizontal";
  double diameter_m = 0.030;
  int steps = 6;
  double tube_friction = 0.0;
  double middle_layer_m = kLayer_m;  // the layered bed's scaled layer
  std::string reduce = "length";     // what --particles cuts of a horizontal bed
};

Setup read_setup(const Params& p) {
  Setup s;
  s.bed = p.text("bed", s.bed);
  s.method = p.text("method", s.method);
  s.axis = p.text("axis", s.axis);
  s.diameter_m = p.number("diameter_mm", 1000 * s.diameter_m) / 1000;
  s.steps = static_cast<int>(p.whole_number("steps", s.steps, 1, 12));
  s.tube_friction = p.number("tube_friction", s.tube_friction);
  s.middle_layer_m = p.number("middle_layer_mm", 1000 * s.middle_layer_m) / 1000;
  s.reduce = p.text("reduce", s.reduce);
  auto bad = [&](const std::string& key, const std::string& what, const std::string& hint) {
    throw DemError(p.where_of(key) + ": " + what, hint);
  };
  if (s.bed != "real" && s.bed != "scaled" && s.bed != "layered" && s.bed != "annular")
    bad("bed", "unknown bed '" + s.bed + "'", "one of real, scaled, layered, annular");
  if (s.method != "tube" && s.method != "excavation")
    bad("method", "unknown method '" + s.method + "'", "one of tube, excavation");
  if (s.axis != "horizontal" && s.axis != "vertical")
    bad("axis", "unknown axis '" + s.axis + "'", "one of horizontal, vertical");
  if (!(s.diameter_m >= 0.005 && s.diameter_m <= 0.2))
    bad("diameter_mm", "must be between 5 and 200", "the study used 15, 30 and 60 (90, 120)");
  if (!(s.tube_friction >= 0 && s.tube_friction <= 2))
    bad("tube_friction", "must be between 0 and 2", "0 (smooth, the default) to about 1");
  // A setting of the other method would be ignored without a word: refused instead.
  if (s.method == "tube" && p.has("steps"))
    bad("steps", "is for method=excavation", "a tube is withdrawn in one go");
  if (s.method == "excavation")
    for (const char* key : {"diameter_mm", "tube_friction"})
      if (p.has(key))
        bad(key, "is for method=tube", "an excavation zone grows by 15 mm a step: set steps");
  if (p.has("middle_layer_mm") && s.bed != "layered")
    bad("middle_layer_mm", "is for bed=layered", "the other beds have no middle layer");
  if (!(s.middle_layer_m >= 0.05 && s.middle_layer_m <= 0.3))
    bad("middle_layer_mm", "must be between 50 and 300",
        "the study's is 100, about one scaled clump deep");
  if (s.reduce != "length" && s.reduce != "width")
    bad("reduce", "unknown reduction '" + s.reduce + "'",
        "length (shorter along the tunnel, the default) or width (narrower across it)");
  if (p.has("reduce") && s.axis != "horizontal")
    bad("reduce", "is for axis=horizontal", "a reduced vertical bed is narrowed around its tube");
  if (s.bed == "layered" && s.axis != "horizontal")
    bad("bed", "the layered bed is for horizontal tunnels", "use bed=annular for vertical ones");
  if (s.bed == "annular" && (s.axis != "vertical" || s.method != "tube"))
    bad("bed", "the annular bed is for vertical tubes", "set axis=vertical method=tube");
  return s;
}

int visibility_class(double f) { return f >= kFullFrom ? 2 : f >= kPartialFrom ? 1 : 0; }

// Active clumps that fell into the tunnel: a sphere centre inside its space, or a sphere reaching
// in across its edge deeper than kCollapseDepthFraction of its width. (A clump that sagged 8 mm
// into a 15 mm tube with its centres outside blocked the view and was never cleared; one that
// only leans on the edge, as the bed's wall does, is not a collapse.)
std::vector<int> collapsed(const Run& run, const TunnelSection& s) {
  const World& w = run.world;
  const double depth = kCollapseDepthFraction * s.width_m();
  std::vector<char> in(w.bodies().size(), 0);
  for (size_t k = 0; k < w.sphere_count(); ++k) {
    if (!w.body_active(w.sphere_body(k))) continue;
    const Eigen::Vector3d x = w.sphere_position(k);
    if (s.contains(x) || s.intrusion_m(x, w.sphere_radius(k)) > depth) in[w.sphere_body(k)] = 1;
  }
  std::vector<int> out;
  for (int b : run.bodies)
    if (in[b]) out.push_back(b);
  return out;
}

// Active clumps whose centre of mass lies inside the tunnel's space.
std::vector<int> centres_in(const Run& run, const TunnelSection& s) {
  std::vector<int> out;
  for (int b : run.bodies)
    if (run.world.body_active(b) && s.contains(run.world.bodies()[b].x)) out.push_back(b);
  return out;
}

int active_count(const Run& run) {
  int n = 0;
  for (int b : run.bodies) n += run.world.body_active(b);
  return n;
}

// A two-sided tube wall along `axis` through `point`, over [a0, a1] of its axis.
Wall tube_wall(const std::string& name, const Eigen::Vector3d& point, const Eigen::Vector3d& axis,
               double radius, double a0, double a1, double friction) {
  Wall t;
  t.kind = Wall::Kind::cylinder;
  t.two_sided = true;
  t.name = name;
  t.point_m = point;
  t.normal = axis;
  t.radius_m = radius;
  t.axial_min_m = a0;
  t.axial_max_m = a1;
  t.friction = friction;
  return t;
}

// Pulls tube wall `id` out along its axis by `travel` at 0.5 m/s: from now on it is replaced by
// a copy moving with that velocity, placed so that it starts where the tube stands.
void withdraw(Run& run, int id, double travel_m) {
  World& w = run.world;
  const double t0 = w.time_s();
  Wall moving = w.walls()[id];
  w.walls()[id].end_s = t0;
  const Eigen::Vector3d v = kWithdraw_m_s * moving.normal;
  moving.point_m -= v * t0;
  moving.motion.velocity_m_s = v;
  moving.start_s = t0;
  moving.end_s = t0 + travel_m / kWithdraw_m_s;
  moving.name += " (withdrawn)";
  w.add_wall(moving);
  w.run_until(moving.end_s);
}

}  // namespace

void check_tunnel_settings(const Params& settings) { read_setup(settings); }

ExperimentResult tunnel(const clumplib::Library& lib, const Properties& props,
                        const ExperimentOptions& o, uint64_t seed) {
  const Setup su = read_setup(o.settings);
  const bool horizontal = su.axis == "horizontal";
  const double d = su.diameter_m, R = d / 2;
  // Clump sizes at real size: the mean volume, bounding radius and equivalent diameter.
  const double v_real = mean_clump_volume_m3(lib, props);
  double rb_real = 0, d_eq = 0;
  int n_t = 0;
  for (const auto& t : lib.templates)
    if (const auto* c = t.with_spheres(props.spheres_per_clump)) {
      rb_real += bounding_radius_m(*c, props.mass_model);
      d_eq += std::cbrt(6 * c->clump.metrics.union_volume_m3 / M_PI), ++n_t;
    }
  rb_real /= n_t, d_eq /= n_t;
  // The box: W across the tunnel and H high; with --particles the bed is shortened along a
  // horizontal tunnel (so its cross-section, layers and tube stay the study's), or narrowed
  // around a vertical one, to hold about that many clumps of the real bed. A shortened bed is
  // never shorter than 2.2 mean bounding radii of a scaled clump, whatever the bed, so that the
  // scaled clumps fit and the beds compare at one --particles. With reduce=width a horizontal
  // bed is narrowed across the tunnel instead, to the same bounds, and keeps the study's length:
  // a short tunnel is easier to see through.
  const double W = d > 0.06 + 1e-9 ? kBoxLarge_m : kBox_m;
  const int full = static_cast<int>(std::ceil(W * W * kBedHeight_m * kSolidFraction / v_real));
  double D_outer = 0;  // the annulus's outer tube: one scaled clump wide
  if (su.bed == "annular") D_outer = d + 2 * kScaled * d_eq;
  // The annular bed's box leaves at least two real clumps' diameters outside the annulus.
  const double side = std::max(W, D_outer + 4 * d_eq);
  double Lx = side, Ly = side;
  if (o.particles > 0) {
    const double f = std::min(1.0, static_cast<double>(o.particles) / full);
    if (horizontal) {
      (su.reduce == "width" ? Ly : Lx) = std::max(W * f, 2.2 * kScaled * rb_real);
    } else {
      const double around = 2.2 * rb_real * (su.bed == "real" ? 1.0 : kScaled);
      Lx = Ly = std::max({W * std::sqrt(f), d + 2 * around, D_outer + 4 * d_eq});
    }
    Lx = std::min(Lx, side), Ly = std::min(Ly, side);
  }
  // The excavation zone grows across the box (a horizontal bed's width, both sides of a
  // vertical one): a reduced box narrower than its last zone would lose every clump to it.
  const double across_m = horizontal ? Ly : std::min(Lx, Ly);
  if (su.method == "excavation" && kZoneStep_m * su.steps >= across_m)
    throw DemError("--set steps: the zone's last width, " +
                       std::to_string(std::lround(1000 * kZoneStep_m * su.steps)) +
                       " mm, is not inside the narrowed box's " +
                       std::to_string(std::lround(1000 * across_m)) + " mm",
                   "fewer steps, or more --particles");
  const double H = kBedHeight_m;
  const double wall_top = H + 1.0;
  Run run(props);
  World& w = run.world;
  add_box(w, Lx, Ly, wall_top, props.wall_friction);
  const Eigen::Vector3d centre(Lx / 2, Ly / 2, 0);

  // Tubes (tube removal only): the tube, and for the annular bed its outer tube. Smooth unless
  // tube_friction is set: a tube with friction drags the clumps resting on it along as it is
  // pulled, and a dragged clump can overtake the tube's trailing end, which has no contact
  // (docs/experiments.md).
  const double tube_friction = su.tube_friction;
  int tube = -1, outer = -1;
  // The study placed the layered bed's tube "directly beneath the middle layer, during the
  // construction of the bed" (sec. 5.1.3): laid on the levelled bottom layer, not poured around.
  // So that tube is added once the bottom layer is in; the other beds are poured around a
  // standing tube, which leaves the shadow of a void under a horizontal one, as in the lab.
  const bool laid_tube = su.method == "tube" && su.bed == "layered";
  double tube_centre_m = kTubeCentre_m;
  auto add_horizontal_tube = [&](double z) {
    tube_centre_m = z;
    tube = w.add_wall(tube_wall("tube", Eigen::Vector3d(0, Ly / 2, z), Eigen::Vector3d::UnitX(), R,
                                -0.05, Lx + 0.05, tube_friction));
  };
  if (su.method == "tube" && !laid_tube) {
    if (horizontal)
      add_horizontal_tube(kTubeCentre_m);
    else
      tube = w.add_wall(
          tube_wall("tube", centre, Eigen::Vector3d::UnitZ(), R, 0, wall_top, tube_friction));
    if (su.bed == "annular")
      outer = w.add_wall(tube_wall("outer tube", centre, Eigen::Vector3d::UnitZ(), D_outer / 2, 0,
                                   wall_top, tube_friction));
  }
  auto axis_distance = [&](const Eigen::Vector3d& x) {
    return std::hypot(x.x() - centre.x(), x.y() - centre.y());
  };

  // Pours clumps of one size up to about height `top` (counted from their volume), settles and
  // strikes off the clumps whose centres lie above `strike` (none when it is infinite).
  const double tube_top = tube >= 0 && horizontal ? tube_centre_m + R : 0.0;
  uint64_t layer_seed = seed;
  // The layer each poured clump belongs to, in pouring order (0: the first or only one), so that
  // a collapse can be traced to the layer it came from.
  std::vector<int> layer_of;  // per entry of run.bodies
  int layers = 0;
  using Spheres = std::vector<std::pair<Eigen::Vector3d, double>>;
  // Large clumps onto a bed of real ones are lowered from rest, not poured (below), and so
  // come in lifts.
  const auto lowered = [](double size_scale, double from) { return size_scale > 1 && from > 0; };
  auto lift = [&](double size_scale, double from, double top, double strike, double area_m2,
                  const std::function<bool(const Spheres&)>& allowed) {
    const double v = v_real * std::pow(size_scale, 3);
    const int count =
        std::max(1, static_cast<int>(std::ceil(1.3 * area_m2 * (top - from) * kSolidFraction / v)));
    const double rb = size_scale * rb_real;
    // From above the layer's top (and the tube's), as into the fill's box: the region's bottom
    // and its height (whole clumps are placed in it).
    double z0 = std::max(top, tube_top) + rb + 0.05;
    double height = std::max(4 * rb, 1.5 * W);
    PourShape shape{size_scale, true, allowed};
    if (lowered(size_scale, from)) {
      // Large clumps onto a bed of real ones are lowered, not poured from high up: the contact
      // stiffness is the real clumps', and a scaled clump (3.2^3 times the mass) landing at
      // speed v sinks about v sqrt(m / kn) into a real sphere: 4 mm of a 5 mm sphere from half
      // a metre up. Placed from rest just above the bed, the highest fall about two of their
      // radii and land at under 2 m/s (about 1.5 mm). Four mean radii high, the region takes
      // clumps up to twice the mean size and reaches above the layer's top.
      z0 = std::max(from, tube_top) + 0.01;
      height = 4 * rb;
      shape.speed_m_s = 0;
    }
    pour(run, lib, props, count, Eigen::Vector3d(0, 0, z0), Eigen::Vector3d(Lx, Ly, z0 + height),
         layer_seed++, count / 2, shape);  // struck off later: half the pour is enough
    if (o.progress)
      o.progress("poured " + std::to_string(active_count(run)) +
                 " clumps by t = " + std::to_string(w.time_s()) + " s");
    settle(run, 2.0 + 2.0 * std::sqrt(area_m2 / (W * W)), 0.02);
    if (std::isfinite(strike)) {
      strike_off(run, strike);
      settle(run, 0.3, 0.02);
    }
    if (o.progress)
      o.progress("layer x" + std::to_string(size_scale).substr(0, 3) + " to " +
                 std::to_string(top) + " m: " + std::to_string(active_count(run)) + " clumps");
  };
  // A layer of clumps in lifts no deeper than the study's layers (100 mm), each lowered onto the
  // last and only the last struck off: a scaled layer lowered in one pour from a region four mean
  // radii high fills no deeper than that region reaches (a 200 mm layer poured at once reached 263
  // to 294 mm from the floor against about 309 at full size). One lift is one pour as before.
  auto layer = [&](double size_scale, double from, double top, double strike, double area_m2,
                   const std::function<bool(const Spheres&)>& allowed) {
    const int lifts = lowered(size_scale, from)
                          ? std::max(1, static_cast<int>(std::ceil((top - from) / kLayer_m - 1e-9)))
                          : 1;
    for (int j = 0; j < lifts; ++j) {
      const bool last = j + 1 == lifts;
      lift(size_scale, from + (top - from) * j / lifts,
           last ? top : from + (top - from) * (j + 1) / lifts, last ? strike : INFINITY, area_m2,
           allowed);
    }
    layer_of.resize(run.bodies.size(), layers++);
  };
  const double area = Lx * Ly;
  // Every sphere between radii a and b of the vertical axis (2 mm clear).
  const auto between = [&](double a, double b) {
    return [&, a, b](const Spheres& spheres) {
      for (const auto& [x, r] : spheres) {
        const double q = axis_distance(x);
        if (q - r < a + 0.002 || q + r > b - 0.002) return false;
      }
      return true;
    };
  };
  std::function<bool(const Spheres&)> clear_of_tube;  // a horizontal tube is below the pour
  if (tube >= 0 && !horizontal) clear_of_tube = between(R, INFINITY);
  const double r_eq = d_eq / 2;
  if (su.bed == "real" || su.bed == "scaled") {
    layer(su.bed == "scaled" ? kScaled : 1.0, 0, H, H, area, clear_of_tube);
  } else if (laid_tube) {
    // The bottom layer, levelled about the tube's bottom (its clumps' tops, not their centres);
    // the tube is laid on its highest sphere under the tube's line, clear of every sphere, and the
    // scaled clumps of the middle layer are poured onto the tube and the bed beside it.
    const double h0 = kTubeCentre_m - R;
    layer(1.0, 0, h0, h0 - r_eq / 2, area, clear_of_tube);
    double z = R;
    for (size_t k = 0; k < w.sphere_count(); ++k) {
      if (!w.body_active(w.sphere_body(k))) continue;
      const Eigen::Vector3d x = w.sphere_position(k);
      const double reach = R + w.sphere_radius(k), dy = x.y() - Ly / 2;
      if (std::abs(dy) < reach) z = std::max(z, x.z() + std::sqrt(reach * reach - dy * dy));
    }
    add_horizontal_tube(z + 0.0005);
    const double h1 = tube_centre_m + R;
    // (The top written h1 + (middle + layer): with the study's 100 mm, h1 + 2 x 100 mm exactly.)
    const double h2 = h1 + su.middle_layer_m, h3 = h1 + (su.middle_layer_m + kLayer_m);
    layer(kScaled, h1, h2, h2, area, clear_of_tube);
    layer(1.0, h2, h3, h3, area, clear_of_tube);
  } else if (su.bed == "layered") {
    const double h1 = kLayer_m, h2 = h1 + su.middle_layer_m,
                 h3 = h1 + (su.middle_layer_m + kLayer_m);
    layer(1.0, 0, h1, h1 - r_eq / 2, area, clear_of_tube);
    layer(kScaled, h1, h2, h2, area, clear_of_tube);
    layer(1.0, h2, h3, h3, area, clear_of_tube);
  } else {  // annular
    const double annulus = M_PI / 4 * (D_outer * D_outer - d * d);
    layer(kScaled, 0, H, H, annulus, between(R, D_outer / 2));
    layer(1.0, 0, H, H, area - annulus - M_PI / 4 * d * d, between(D_outer / 2, INFINITY));
    withdraw(run, outer, surface_height_m(w) + 0.02);
    settle(run, 1.5, 0.02);
    strike_off(run, H);
    settle(run, 0.3, 0.02);
  }
  ExperimentResult r;
  r.scalars.push_back({"bed_clumps", active_count(run)});
  r.scalars.push_back({"bed_height_m", surface_height_m(w)});
  snapshot(run, o, "tunnel_seed" + std::to_string(seed) + "_bed");
  Curve curve{
      "stages", {"stage", "width_m", "free_fraction", "visibility", "collapsed_clumps"}, {}};

  TunnelSection sec;
  sec.axis = horizontal ? 0 : 2;
  sec.a0 = 0;
  sec.a1 = horizontal ? Lx : H;
  if (su.method == "tube") {
    sec.disc = true;
    sec.radius = R;
    sec.uc = horizontal ? Ly / 2 : centre.x();
    sec.vc = horizontal ? tube_centre_m : centre.y();
    const double f0 = tunnel_free_fraction(w, sec);
    // Where each clump is before the tube goes: the height of its centre of mass (a horizontal
    // tube), and (the layered bed) whether it reaches to within a real clump's diameter of the
    // tube's surface.
    std::vector<double> z_before(w.bodies().size(), 0);
    std::vector<char> by_tube(w.bodies().size(), 0);
    for (int b : run.bodies) z_before[b] = w.bodies()[b].x.z();
    if (su.bed == "layered")
      for (size_t k = 0; k < w.sphere_count(); ++k) {
        const Eigen::Vector3d x = w.sphere_position(k);
        const double gap =
            std::hypot(x.y() - Ly / 2, x.z() - tube_centre_m) - w.sphere_radius(k) - R;
        if (w.body_active(w.sphere_body(k)) && gap < d_eq) by_tube[w.sphere_body(k)] = 1;
      }
    if (o.progress) o.progress("withdrawing the tube at t = " + std::to_string(w.time_s()) + " s");
    withdraw(run, tube, horizontal ? Lx + 0.1 : surface_height_m(w) + 0.02);
    if (o.progress) o.progress("tube out at t = " + std::to_string(w.time_s()) + " s");
    settle(run, 1.5, 0.02);
    snapshot(run, o, "tunnel_seed" + std::to_string(seed) + "_removed");
    const double f = tunnel_free_fraction(w, sec);
    const std::vector<int> fallen = collapsed(run, sec);
    // As in the lab: the collapsed clumps are taken out and the tunnel judged again.
    for (int b : fallen) w.remove_body(b);
    settle(run, 1.0, 0.02);
    const double fc = tunnel_free_fraction(w, sec);
    const int later = static_cast<int>(collapsed(run, sec).size());
    snapshot(run, o, "tunnel_seed" + std::to_string(seed) + "_cleared");
    curve.rows.push_back({0, d, f0, static_cast<double>(visibility_class(f0)), 0});
    curve.rows.push_back(
        {1, d, f, static_cast<double>(visibility_class(f)), static_cast<double>(fallen.size())});
    curve.rows.push_back(
        {2, d, fc, static_cast<double>(visibility_class(fc)), static_cast<double>(later)});
    r.scalars.push_back({"free_fraction_with_tube", f0});
    r.scalars.push_back({"free_fraction", f});
    r.scalars.push_back({"visibility", visibility_class(f)});
    r.scalars.push_back({"fully_visible", visibility_class(f) == 2});
    r.scalars.push_back({"visible", visibility_class(f) >= 1});
    r.scalars.push_back({"collapsed_clumps", static_cast<double>(fallen.size())});
    // Where the collapsed clumps came from (docs/experiments.md): for a horizontal tube, from
    // above its top or beside it (the centre of mass before withdrawal above the tube's top, or
    // not: a large clump beside the tube can have its centre below the tube's bottom); for the
    // layered bed, from which layer; and how many clumps of its top layer had come down through
    // the scaled layer to within a real clump's diameter of the tube before it was withdrawn
    // (the study blamed its layered bed's collapses on these).
    if (horizontal) {
      int above = 0;
      for (int b : fallen) above += z_before[b] > tube_centre_m + R;
      r.scalars.push_back({"collapsed_from_above", above});
      r.scalars.push_back({"collapsed_from_beside", static_cast<double>(fallen.size() - above)});
    }
    if (su.bed == "layered") {
      std::vector<int> layer_index(w.bodies().size(), 0);
      for (size_t i = 0; i < run.bodies.size(); ++i) layer_index[run.bodies[i]] = layer_of[i];
      static const char* names[] = {"bottom", "middle", "top"};
      int from[3] = {0, 0, 0}, top_by_tube = 0;
      for (int b : fallen) ++from[layer_index[b]];
      for (int b : run.bodies) top_by_tube += by_tube[b] && layer_index[b] == 2;
      for (int k = 0; k < 3; ++k)
        r.scalars.push_back({std::string("collapsed_") + names[k] + "_layer", from[k]});
      r.scalars.push_back({"top_layer_clumps_by_tube", top_by_tube});
    }
    r.scalars.push_back({"free_fraction_cleared", fc});
    r.scalars.push_back({"visibility_cleared", visibility_class(fc)});
    r.scalars.push_back({"fully_visible_cleared", visibility_class(fc) == 2});
    r.scalars.push_back({"collapsed_after_clearing", later});
  } else {
    // Excavation: the zone grows by 15 mm a step; what fell into it is removed with the next.
    sec.disc = false;
    int stable = 0;
    bool broken = false;
    for (int k = 1; k <= su.steps; ++k) {
      const double width = kZoneStep_m * k;
      if (horizontal) {
        sec.u0 = Ly / 2 - width / 2, sec.u1 = Ly / 2 + width / 2;
        sec.v0 = 0, sec.v1 = kZoneHeight_m;
      } else {
        sec.u0 = centre.x() - width / 2, sec.u1 = centre.x() + width / 2;
        sec.v0 = centre.y() - width / 2, sec.v1 = centre.y() + width / 2;
      }
      // As the study did: the clumps whose centres (of mass) lie in the zone are removed.
      for (int b : centres_in(run, sec)) w.remove_body(b);
      settle(run, 1.0, 0.02);
      const double f = tunnel_free_fraction(w, sec);
      const int fallen = static_cast<int>(centres_in(run, sec).size());
      const int cls = visibility_class(f);
      if (cls == 0) broken = true;
      if (!broken) ++stable;
      curve.rows.push_back({static_cast<double>(k), width, f, static_cast<double>(cls),
                            static_cast<double>(fallen)});
      const std::string key = "step" + std::to_string(k) + "_";
      r.scalars.push_back({key + "free_fraction", f});
      r.scalars.push_back({key + "visibility", cls});
      r.scalars.push_back({key + "collapsed_clumps", fallen});
      snapshot(run, o, "tunnel_seed" + std::to_string(seed) + "_step" + std::to_string(k));
    }
    r.scalars.push_back({"stable_steps", stable});
  }
  if (su.method == "tube" && horizontal) r.scalars.push_back({"tube_centre_m", tube_centre_m});
  r.scalars.push_back({"box_length_m", horizontal ? Lx : H});
  r.scalars.push_back({"box_width_m", Ly});
  r.curves.push_back(curve);
  r.clumps = active_count(run);
  r.simulated_s = w.time_s();
  r.sphere_steps = w.steps() * static_cast<int64_t>(w.sphere_count());
  return r;
}

}  // namespace dem::lab
