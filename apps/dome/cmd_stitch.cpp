// dome stitch: cube faces -> one dome frame (SPEC §7, §11), and the warp's
// exports (Paul Bourke warp mesh, dense float maps).

#include <chrono>
#include <cmath>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "apps/dome/cli_common.h"
#include "apps/dome/commands.h"
#include "calib/lens_file.h"
#include "optimise/mount_positions.h"
#include "projection/atomic_file.h"
#include "projection/cube_faces.h"
#include "projection/error.h"
#include "projection/exact_view_map.h"
#include "projection/stitcher.h"
#include "projection/view_map.h"
#include "projection/warp_mesh.h"

namespace dome::cli {
namespace {

// The flags that choose the geometry, i.e. which ViewMap the warp table is
// built from. SPIClops mode (--settings) now; the exact mode adds
// --lens L.json --setup NAME --eye-height M here and in view_map_from_args.
struct ViewArgs {
  std::string settings;
  FrameGeometry frame;
  // Exact mode (SPEC §7b, docs/SUBJECT.md).
  std::string lens, setup, profile;
  double eye_height = std::nan(""), eye_distance = std::nan("");
};

void add_view_flags(CLI::App* cmd, ViewArgs* v) {
  cmd->add_option("--settings", v->settings,
                  "SPIClops mode: EY,EZ,LY,LZ in dome radii (use --settings=... for a leading minus)");
  cmd->add_option("--width", v->frame.width, "Frame width in pixels")->capture_default_str();
  cmd->add_option("--height", v->frame.height, "Frame height in pixels")->capture_default_str();
  cmd->add_option("--circle-cx", v->frame.centre_x_px, "Image-circle centre x (px)")->capture_default_str();
  cmd->add_option("--circle-cy", v->frame.centre_y_px, "Image-circle centre y from the top (px)")
      ->capture_default_str();
  cmd->add_option("--circle-radius", v->frame.radius_px, "Image-circle radius (px)")->capture_default_str();
  cmd->add_option("--lens", v->lens, "Exact mode: lens file from `dome lens fit` (with --setup and --eye-height)");
  cmd->add_option("--setup", v->setup, "Exact mode: survey setup whose refined pose places the lens");
  cmd->add_option("--eye-height", v->eye_height, "Exact mode: eye level above the floor (m)");
  cmd->add_option("--eye-distance", v->eye_distance, "Exact mode: eye behind the lens (m); default the profile's");
  cmd->add_option("--profile", v->profile, "Exact mode: dome profile JSON (default the VisionStation)");
}

// Builds the ViewMap the flags describe; throws InputError for bad values.
std::unique_ptr<ViewMap> view_map_from_args(const ViewArgs& v, nlohmann::json* summary) {
  v.frame.validate();
  if (!v.lens.empty()) {
    if (!v.settings.empty()) throw InputError("", 0, "--settings", "give either --settings or --lens, not both");
    if (v.setup.empty()) throw InputError("", 0, "--setup", "exact mode needs --setup NAME of the lens file");
    if (!std::isfinite(v.eye_height)) throw InputError("", 0, "--eye-height", "exact mode needs the eye level (m)");
    const DomeProfile profile = v.profile.empty() ? DomeProfile{} : read_dome_profile(v.profile);
    const LensFile lens = read_lens_file(v.lens);
    if (lens.frame != v.frame) {
      throw InputError(v.lens, 0, "frame", "the lens was calibrated for a " + std::to_string(lens.frame.width) + "x" +
                                               std::to_string(lens.frame.height) +
                                               " frame: pass --width/--height/--circle-* to match");
    }
    const LensPose pose = lens.setup(v.setup).pose;
    const Eigen::Vector3d eye = subject_eye(profile, v.eye_height, pose,
                                            std::isfinite(v.eye_distance) ? v.eye_distance : profile.eye_behind_lens_m);
    (*summary)["mode"] = "exact";
    (*summary)["setup"] = v.setup;
    (*summary)["eye_m"] = {eye.x(), eye.y(), eye.z()};
    return std::make_unique<ExactViewMap>(lens.lens, pose, eye, profile);
  }
  if (v.settings.empty()) throw InputError("", 0, "--settings", "give the stitcher settings EY,EZ,LY,LZ");
  const SweetSpotSettings s = SweetSpotSettings::parse(v.settings);
  (*summary)["mode"] = "spiclops";
  (*summary)["settings"] = {s.ey, s.ez, s.ly, s.lz};
  return std::make_unique<SweetSpotViewMap>(v.frame, s);
}

struct StitchArgs {
  ViewArgs view;
  std::string faces;
  std::string out;
  std::string interp = "bilinear";
  std::string background = "0,0,0";
  int threads = 0;
  std::string mesh_out;
  int mesh_step = 8;
  std::string maps_out;
  bool json = false;
};

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void run_stitch(const StitchArgs& a) {
  nlohmann::json summary;
  // Everything is checked before anything is written.
  const std::unique_ptr<ViewMap> view = view_map_from_args(a.view, &summary);
  StitchOptions options;
  options.interpolation = interpolation_from_name(a.interp);
  options.background_rgba = background_from_text(a.background);
  if (a.threads < 0) throw InputError("", 0, "--threads", "must be 0 (all) or a positive number");
  options.threads = a.threads;
  if (a.mesh_step < 1) throw InputError("", 0, "--mesh-step", "must be a positive number of pixels");
  CubeFaces faces = load_cube_faces(a.faces);

  auto t0 = std::chrono::steady_clock::now();
  const Stitcher stitcher(WarpTable::build(*view, faces.face_px(), options.threads), options);
  const double table_ms = ms_since(t0);
  cv::Mat frame;
  t0 = std::chrono::steady_clock::now();
  stitcher.stitch(faces, frame);
  const double stitch_ms = ms_since(t0);

  {
    AtomicFile file(a.out);
    bool ok = false;
    try {
      ok = cv::imwrite(file.temp_path(), frame);
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (!ok) throw InputError(a.out, 0, "--out", "cannot write the frame (use a .png name)");
    file.commit();
  }
  if (!a.mesh_out.empty()) write_warp_mesh(a.mesh_out, make_warp_mesh(*view, a.mesh_step));
  if (!a.maps_out.empty()) write_float_maps(a.maps_out, *view);

  nlohmann::json names = nlohmann::json::array();
  for (Face f : kAllFaces) {
    if (faces.has(f)) names.push_back(face_name(f));
  }
  summary["out"] = a.out;
  summary["faces"] = names;
  summary["face_px"] = faces.face_px();
  summary["width"] = frame.cols;
  summary["height"] = frame.rows;
  summary["channels"] = frame.channels();
  summary["bits"] = frame.depth() == CV_16U ? 16 : 8;
  summary["drawn_pixels"] = stitcher.table().drawn_pixels();
  summary["interp"] = interpolation_name(options.interpolation);
  summary["table_ms"] = table_ms;
  summary["stitch_ms"] = stitch_ms;
  if (!a.mesh_out.empty()) summary["mesh_out"] = a.mesh_out;
  if (!a.maps_out.empty()) summary["maps_out"] = a.maps_out;
  print_summary(summary, a.json);
}

}  // namespace

void add_stitch_command(CLI::App& app) {
  auto args = std::make_shared<StitchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "stitch",
      "Stitch cube faces (front.png, right.png, left.png, back.png, top.png, bottom.png; any subset, square, "
      "same size, 8- or 16-bit RGB or RGBA) into a dome frame. Missing faces and pixels outside the image "
      "circle or frame get the background colour");
  cmd->add_option("--faces", args->faces, "Folder holding the face images")->required();
  cmd->add_option("--out", args->out, "Output frame (PNG, written atomically)")->required();
  add_view_flags(cmd, &args->view);
  cmd->add_option("--interp", args->interp, "Interpolation: bilinear (seamless across face edges) or nearest")
      ->capture_default_str();
  cmd->add_option("--background", args->background, "Background colour R,G,B or R,G,B,A (0-255)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "1: one thread; 0: OpenCV's pool (all cores)")->capture_default_str();
  cmd->add_option("--mesh-out", args->mesh_out, "Also write the warp as a Paul Bourke warp mesh (text)");
  cmd->add_option("--mesh-step", args->mesh_step, "Warp-mesh node spacing in output pixels")->capture_default_str();
  cmd->add_option("--maps-out", args->maps_out,
                  "Also write dense float maps (.npy, height x width x 2 float32: the 180-degree fisheye "
                  "pixel each output pixel shows, NaN for background)");
  add_json_flag(*cmd, &args->json);
  cmd->callback([args] { run_stitch(*args); });
}

}  // namespace dome::cli
