#include "rope/render/view_plan.h"

#include "rope/render/errors.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <sstream>

namespace rope::render {
namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string fixed1(double v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << v;
  return s.str();
}

std::string boxText(const Box& b) {
  std::ostringstream s;
  s << b.min.x() << "," << b.min.y() << "," << b.min.z() << " " << b.max.x() << "," << b.max.y()
    << "," << b.max.z();
  return s.str();
}

bool finiteBox(const Box& b) { return !b.empty() && b.min.allFinite() && b.max.allFinite(); }

void checkRange(const char* field, double v, double lo, double hi, bool lo_open, bool hi_open) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok) {
    throw InputError("", field, num(v),
                     std::string("must be in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
                         (hi_open ? ")" : "]"));
  }
}

// The image's up for a top view and the level side direction, so that the box's longer
// horizontal axis runs across the image.
struct Orientation {
  Eigen::Vector3d top_up;
  Eigen::Vector3d side_to_eye;
  std::string side_name;
  std::string top_note;
  Eigen::Vector3d other_side_to_eye;  // the level side view along the other horizontal axis
  std::string other_side_name;
};

Orientation orient(const Box& b) {
  if (b.size().x() >= b.size().y()) {
    return {Eigen::Vector3d::UnitY(),
            -Eigen::Vector3d::UnitY(),
            "from -y",
            "",
            Eigen::Vector3d::UnitX(),
            "from +x"};
  }
  // Long along y: look from +x (y runs to the right), and turn the top view so that y runs to
  // the right too (-x up on the image).
  return {-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(),  "from +x",
          " (+y to the right)",      -Eigen::Vector3d::UnitY(), "from -y"};
}

}  // namespace

std::string toString(WorldShape shape) {
  switch (shape) {
    case WorldShape::kCompact:
      return "compact";
    case WorldShape::kFlat:
      return "flat";
    case WorldShape::kTall:
      return "tall";
  }
  return "unknown";
}

WorldShape classifyShape(const Box& box, double ratio) {
  if (!finiteBox(box)) throw InputError("", "box", boxText(box), "need a finite non-empty box");
  checkRange("ratio", ratio, 0.0, 1.0, true, true);
  const Eigen::Vector3d s = box.size();
  const double horizontal_min = std::min(s.x(), s.y());
  const double horizontal_max = std::max(s.x(), s.y());
  if (s.z() <= ratio * horizontal_min) return WorldShape::kFlat;
  if (horizontal_max <= ratio * s.z()) return WorldShape::kTall;
  return WorldShape::kCompact;
}

void ViewPlanOptions::validate() const {
  if (!std::isfinite(aspect) || aspect <= 0.0) {
    throw InputError("", "aspect", num(aspect), "must be positive");
  }
  checkRange("fov_y_deg", fov_y_deg, 0.0, 180.0, true, true);
  checkRange("context_m", context_m, 0.0, 1e9, false, false);
  checkRange("context_fraction", context_fraction, 0.0, 1.0, true, true);
  checkRange("pad_m", pad_m, 0.0, 1e9, false, false);
  checkRange("crop_pad_m", crop_pad_m, 0.0, 1e9, false, false);
  checkRange("shape_ratio", shape_ratio, 0.0, 1.0, true, true);
  checkRange("raised_side_elevation_deg", raised_side_elevation_deg, 0.0, 90.0, true, true);
  checkRange("map_cut_fraction", map_cut_fraction, 0.0, 1.0, true, false);
}

ViewPlan planViews(const Box& world, const Box& mission, const Box& mapped,
                   const ViewPlanOptions& o) {
  o.validate();
  if (!finiteBox(world)) {
    throw InputError("", "world", boxText(world), "need a finite non-empty world box");
  }
  for (const auto& [name, b] : {std::pair<const char*, const Box*>{"mission", &mission},
                                std::pair<const char*, const Box*>{"mapped", &mapped}}) {
    if (!b->empty() && !finiteBox(*b)) {
      throw InputError("", name, boxText(*b), "must be finite (or empty)");
    }
  }
  ViewPlan plan;
  plan.shape = classifyShape(world, o.shape_ratio);

  // The frame: the mission and the mapped region around it, never much beyond the world.
  Box f;
  if (!mission.empty()) {
    f = mission;
    const double context_m = std::min(o.context_m, o.context_fraction * mission.size().maxCoeff());
    f.extend(mapped.intersection(mission.grown(context_m)));
  } else if (!mapped.empty()) {
    f = mapped;
  } else {
    f = world;
  }
  f = f.grown(o.pad_m);
  const Box inside = f.intersection(world.grown(o.pad_m));
  plan.frame = inside.empty() ? f : inside;
  const Box crop = plan.frame.grown(o.crop_pad_m);
  if (!crop.contains(world)) plan.crop = crop;

  const Orientation orientation = orient(plan.frame);
  const auto view = [&](const std::string& slot, const std::string& caption,
                        const Eigen::Vector3d& to_eye, const Eigen::Vector3d& up, const Box& box) {
    return PlannedView{slot, caption, fitCameraFrom(to_eye, up, box, o.aspect, o.fov_y_deg)};
  };
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  if (plan.shape == WorldShape::kFlat) {
    // Raise the side direction: the long axis still runs across the image.
    const Eigen::Vector3d raised =
        std::cos(o.raised_side_elevation_deg * std::numbers::pi / 180.0) * orientation.side_to_eye +
        std::sin(o.raised_side_elevation_deg * std::numbers::pi / 180.0) * z;
    plan.views.push_back(view("side",
                              "side view " + orientation.side_name + " raised " +
                                  num(o.raised_side_elevation_deg) + " deg (flat mine)",
                              raised, z, plan.frame));
  } else {
    plan.views.push_back(
        view("side", "side view " + orientation.side_name, orientation.side_to_eye, z, plan.frame));
  }
  if (plan.shape == WorldShape::kTall) {
    plan.views.push_back(view("top", "side view " + orientation.other_side_name + " (tall stope)",
                              orientation.other_side_to_eye, z, plan.frame));
  } else {
    plan.views.push_back(
        view("top", "top view" + orientation.top_note, z, orientation.top_up, plan.frame));
  }
  plan.views.push_back(view("oblique", "oblique view", directionFrom(-135.0, 35.0), z, plan.frame));

  // The map panel: the whole mapped region.
  const Box m = mapped.empty() ? plan.frame : mapped;
  if (plan.shape == WorldShape::kFlat) {
    const Orientation map_orientation = orient(m);
    const double z_cut = m.min.z() + o.map_cut_fraction * m.size().z();
    plan.map = view("map", "OctoMap built in flight, top, cut above z " + fixed1(z_cut) + " m", z,
                    map_orientation.top_up, m);
    plan.map_cut_plane = Eigen::Vector4d(0.0, 0.0, -1.0, z_cut);
  } else {
    plan.map =
        view("map", "OctoMap built in flight (occupied cells)", directionFrom(-135.0, 35.0), z, m);
  }
  return plan;
}

}  // namespace rope::render
