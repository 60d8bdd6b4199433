// dome project: map pixels through the sweet-spot model (SPEC §3, §11).

#include <memory>
#include <string>

#include "apps/dome/cli_common.h"
#include "apps/dome/commands.h"
#include "projection/atomic_file.h"
#include "projection/frame_geometry.h"
#include "projection/sweet_spot.h"

namespace dome::cli {
namespace {

struct ProjectArgs {
  std::string settings;
  bool inverse = false;
  std::string in;
  std::string out;
  bool json = false;
  FrameGeometry frame;
};

void run_project(const ProjectArgs& a) {
  const SweetSpotSettings settings = SweetSpotSettings::parse(a.settings);
  a.frame.validate();
  const SweetSpotMap map(a.frame, settings);
  const auto points = read_pixel_csv(a.in);

  std::string text = "x_px,y_px,visible\n";
  text.reserve(points.size() * 44 + text.size());
  size_t visible = 0;
  for (const auto& p : points) {
    const MappedPixel m = a.inverse ? map.reference_from_frame(p) : map.frame_from_reference(p);
    append_number(&text, m.pixel.x());
    text += ',';
    append_number(&text, m.pixel.y());
    text += m.visible ? ",1\n" : ",0\n";
    visible += m.visible;
  }
  write_file_atomic(a.out, text);

  print_summary({{"points", points.size()},
                 {"visible", visible},
                 {"inverse", a.inverse},
                 {"settings", {settings.ey, settings.ez, settings.ly, settings.lz}},
                 {"frame", to_json(a.frame)},
                 {"out", a.out}},
                a.json);
}

}  // namespace

void add_project_command(CLI::App& app) {
  auto args = std::make_shared<ProjectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "project",
      "Map pixels through the sweet-spot model: reference pixel -> where the stitcher draws it with the "
      "given settings (or, with --inverse, output pixel -> the reference pixel it samples)");
  cmd->add_option("--settings", args->settings, "EY,EZ,LY,LZ in dome radii (use --settings=... for a leading minus)")
      ->required();
  cmd->add_flag("--inverse", args->inverse, "Map output pixels to reference pixels");
  cmd->add_option("--in", args->in, "Input CSV with columns x_px,y_px")->required();
  cmd->add_option("--out", args->out, "Output CSV x_px,y_px,visible (written atomically)")->required();
  cmd->add_option("--width", args->frame.width, "Frame width in pixels")->capture_default_str();
  cmd->add_option("--height", args->frame.height, "Frame height in pixels")->capture_default_str();
  cmd->add_option("--circle-cx", args->frame.centre_x_px, "Image-circle centre x (px)")->capture_default_str();
  cmd->add_option("--circle-cy", args->frame.centre_y_px, "Image-circle centre y from the top (px)")
      ->capture_default_str();
  cmd->add_option("--circle-radius", args->frame.radius_px, "Image-circle radius (px)")->capture_default_str();
  add_json_flag(*cmd, &args->json);
  cmd->callback([args] { run_project(*args); });
}

}  // namespace dome::cli
