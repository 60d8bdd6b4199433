#include "tests/calib/drawn_marks_util.h"

#include "projection/ideal_lens.h"

namespace dome::test {

Marks drawn(const SweetSpotSettings& s, const CorridorOptions& corridor) {
  const CorridorScene scene = make_corridor_scene(corridor);
  const FrameGeometry f;
  const SweetSpotMap map(f, s);
  Marks m;
  for (const CorridorMark& mark : scene.marks) {
    const Eigen::Vector3d d = scene.camera_from_mark(mark);
    if (projection_angle(d) >= kHalfPi) continue;
    const MappedPixel p = map.frame_from_reference(pixel_from_ray(f, d));
    if (!p.visible || p.pixel.y() > f.height - 20.0) continue;
    m.px.push_back(p.pixel);
    m.id.push_back(mark.id);
  }
  return m;
}

}  // namespace dome::test
