// dome reproject: a reference frame (stitched with all settings zero) ->
// the frame the stitcher would make with other settings (thesis section 4.2).

#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "apps/dome/cli_common.h"
#include "apps/dome/commands.h"
#include "projection/atomic_file.h"
#include "projection/error.h"
#include "projection/reproject.h"

namespace dome::cli {
namespace {

struct ReprojectArgs {
  std::string in;
  std::string out;
  std::string settings;
  std::string interp = "bilinear";
  std::string background = "0,0,0";
  FrameGeometry frame;
  bool json = false;
};

void run_reproject(const ReprojectArgs& a) {
  const SweetSpotSettings settings = SweetSpotSettings::parse(a.settings);
  a.frame.validate();
  StitchOptions options;
  options.interpolation = interpolation_from_name(a.interp);
  options.background_rgba = background_from_text(a.background);
  cv::Mat reference;
  try {
    reference = cv::imread(a.in, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception&) {
    reference.release();
  }
  if (reference.empty()) throw InputError(a.in, 0, "", "cannot read the file as an image");
  if (reference.cols != a.frame.width || reference.rows != a.frame.height) {
    throw InputError(a.in, 0, "", "the reference frame is " + std::to_string(reference.cols) + " x " +
                                      std::to_string(reference.rows) + ", expected " + std::to_string(a.frame.width) +
                                      " x " + std::to_string(a.frame.height) + " (--width, --height)");
  }
  const Reprojector rp(a.frame, settings, options);
  cv::Mat out;
  try {
    rp.reproject(reference, out);
  } catch (const InputError& e) {
    throw e.in_file(a.in);
  }
  AtomicFile file(a.out);
  bool ok = false;
  try {
    ok = cv::imwrite(file.temp_path(), out);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw InputError(a.out, 0, "--out", "cannot write the frame (use a .png name)");
  file.commit();
  print_summary({{"in", a.in},
                 {"out", a.out},
                 {"settings", {settings.ey, settings.ez, settings.ly, settings.lz}},
                 {"interp", interpolation_name(options.interpolation)},
                 {"width", out.cols},
                 {"height", out.rows}},
                a.json);
}

}  // namespace

void add_reproject_command(CLI::App& app) {
  auto args = std::make_shared<ReprojectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproject",
      "Reproject a reference frame (stitched with settings 0,0,0,0) to other settings: each output pixel shows "
      "the reference pixel of the inverse sweet-spot map (as `dome project --inverse`)");
  cmd->add_option("--in", args->in, "Reference frame (PNG)")->required();
  cmd->add_option("--out", args->out, "Output frame (PNG, written atomically)")->required();
  cmd->add_option("--settings", args->settings, "EY,EZ,LY,LZ in dome radii (use --settings=... for a leading minus)")
      ->required();
  cmd->add_option("--interp", args->interp, "bilinear or nearest")->capture_default_str();
  cmd->add_option("--background", args->background, "Background colour R,G,B or R,G,B,A (0-255)")
      ->capture_default_str();
  cmd->add_option("--width", args->frame.width, "Frame width in pixels")->capture_default_str();
  cmd->add_option("--height", args->frame.height, "Frame height in pixels")->capture_default_str();
  cmd->add_option("--circle-cx", args->frame.centre_x_px, "Image-circle centre x (px)")->capture_default_str();
  cmd->add_option("--circle-cy", args->frame.centre_y_px, "Image-circle centre y from the top (px)")
      ->capture_default_str();
  cmd->add_option("--circle-radius", args->frame.radius_px, "Image-circle radius (px)")->capture_default_str();
  add_json_flag(*cmd, &args->json);
  cmd->callback([args] { run_reproject(*args); });
}

}  // namespace dome::cli
