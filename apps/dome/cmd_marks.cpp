// dome marks: mark extraction, label matching and the validation of the
// sweet-spot model (SPEC §5, §11; thesis section 4.2.2).
//   dome marks extract --in F.png --json
//   dome marks experiment --out DIR --json
//   dome marks validate --frames DIR [--settings S.csv] --out DIR --json

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "apps/dome/cli_common.h"
#include "apps/dome/commands.h"
#include "apps/dome/flag_groups.h"
#include "calib/marks_experiment.h"
#include "projection/core/atomic_file.h"
#include "projection/core/csv.h"
#include "projection/core/error.h"
#include "projection/core/text.h"
#include "projection/image_file.h"
#include "projection/core/json.h"

namespace dome::cli {
namespace {

constexpr char kExtractHelp[] =
    "Extract the white marks of a stitched frame (threshold, 8-connected labels, wheelchair and "
    "circle-edge removal, merging)";

namespace fs = std::filesystem;

void add_extraction_flags(Command& cmd, MarkExtractionOptions* o) {
  cmd.option("--threshold", &o->threshold,
             "Grey level (0..1) at or above which a pixel is a mark's (thesis: 1/255)", "threshold")
      ->capture_default_str();
  cmd.option("--merge-distance", &o->merge_distance_px, "Algorithm 4.1: pieces this close (px) are one mark",
             "merge_distance_px")
      ->capture_default_str();
  cmd.option("--merge-max-area", &o->merge_max_area_px,
             "Merge only pieces smaller than this (thesis: 7 px); 0 = any size", "merge_max_area_px")
      ->capture_default_str();
  cmd.option("--min-area", &o->min_area_px, "Drop marks with fewer pixels (raise for noisy frames)",
             "min_area_px")
      ->capture_default_str();
  cmd.option("--circle-margin", &o->circle_margin_px,
             "Labels this close (px) to the circle edge are artefacts", "circle_margin_px")
      ->capture_default_str();
  cmd.flag("--weighted", &o->intensity_weighted, "Intensity-weighted centroids");
  cmd.flag("!--keep-cut", &o->drop_cut_marks, "Keep marks cut by the top, left or right frame border");
  add_frame_flags(cmd, &o->frame);
}

// A frame's name as one CSV field: experiment frames are named by their
// settings "EY,EZ,LY,LZ", whose commas would split it.
std::string csv_field(std::string name) {
  for (char& c : name)
    if (c == ',') c = ';';
  return name;
}

std::string settings_text(const SweetSpotSettings& s) {
  auto num = [](double v) {
    std::string t;
    append_number(&t, std::abs(v) < 1e-12 ? 0.0 : v);
    return t;
  };
  return num(s.ey) + "," + num(s.ez) + "," + num(s.ly) + "," + num(s.lz);
}

// frame_<EY>_<EZ>_<LY>_<LZ>.png: the names the experiment writes and
// `validate` reads.
std::string frame_file_name(const SweetSpotSettings& s) {
  std::string t = settings_text(s);
  std::replace(t.begin(), t.end(), ',', '_');
  return "frame_" + t + ".png";
}

nlohmann::json validation_summary(const MarksValidation& v) {
  int unmatched = 0;
  nlohmann::json assisted = nlohmann::json::array();
  for (const MarksFrameSummary& f : v.frames) {
    unmatched += f.unmatched;
    if (f.model_assisted) assisted.push_back(settings_text(f.settings));
  }
  return {{"frames", v.frames.size()},
          {"positions", v.positions.size()},
          {"slope_x", v.fit_x.slope},
          {"slope_y", v.fit_y.slope},
          {"intercept_x", v.fit_x.intercept},
          {"intercept_y", v.fit_y.intercept},
          {"r2_x", v.fit_x.r2},
          {"r2_y", v.fit_y.r2},
          {"mean_px", v.mean_px},
          {"sd_px", v.sd_px},
          {"median_px", v.median_px},
          {"p95_px", v.p95_px},
          {"max_px", v.max_px},
          {"labelled_correct",
           v.labelled_correct < 0 ? nlohmann::json(nullptr) : nlohmann::json(v.labelled_correct)},
          {"positions_possible",
           v.positions_possible < 0 ? nlohmann::json(nullptr) : nlohmann::json(v.positions_possible)},
          {"unmatched", unmatched},
          {"model_assisted_frames", assisted},
          {"start_frame", v.start_frame >= 0 ? v.frames[static_cast<size_t>(v.start_frame)].name : ""},
          // The richest frame of the reference set (the thesis's had 60).
          {"start_frame_marks", v.start_frame >= 0 ? v.frames[static_cast<size_t>(v.start_frame)].marks : 0}};
}

// positions.csv and frames.csv (what plot_marks.py draws) and summary.json.
void write_validation(OutputSet* outputs, const std::string& dir, const MarksValidation& v,
                      const nlohmann::json& summary) {
  CsvWriter pos("frame,EY,EZ,LY,LZ,label,truth,correct,x_px,y_px,pred_x_px,pred_y_px");
  for (const MarkPosition& p : v.positions) {
    const MarksFrameSummary& f = v.frames[static_cast<size_t>(p.frame)];
    pos.text(csv_field(f.name)).text(settings_text(f.settings)).integer(p.label).integer(p.truth);
    pos.integer(p.correct ? 1 : 0).number(p.measured.x()).number(p.measured.y());
    pos.number(p.predicted.x()).number(p.predicted.y()).end_row();
  }
  CsvWriter frames("frame,EY,EZ,LY,LZ,marks,positions,unmatched,model_assisted,parent");
  for (const MarksFrameSummary& f : v.frames) {
    frames.text(csv_field(f.name)).text(settings_text(f.settings)).integer(f.marks).integer(f.positions);
    frames.integer(f.unmatched).integer(f.model_assisted ? 1 : 0);
    frames.text(f.parent >= 0 ? csv_field(v.frames[static_cast<size_t>(f.parent)].name) : std::string())
        .end_row();
  }
  outputs->write((fs::path(dir) / "positions.csv").string(), pos.str());
  outputs->write((fs::path(dir) / "frames.csv").string(), frames.str());
  outputs->write((fs::path(dir) / "summary.json").string(), json_text(summary, 2) + "\n");
}

// ---- extract --------------------------------------------------------------

struct ExtractArgs {
  std::string in;
  std::string out;
  MarkExtractionOptions options;
};

void run_extract(const ExtractArgs& a, bool json) {
  check_output_folder(a.out, "--out");
  const cv::Mat img = read_image(a.in);
  MarkExtractionOptions o = a.options;
  if (img.cols != o.frame.width || img.rows != o.frame.height) {
    throw InputError(a.in, 0, "image",
                     "the frame is " + std::to_string(img.cols) + " x " + std::to_string(img.rows) +
                         " px but --width/--height say " + std::to_string(o.frame.width) + " x " +
                         std::to_string(o.frame.height));
  }
  const MarkExtraction ex = with_file(a.in, [&] { return extract_marks(img, o); });
  nlohmann::json marks = nlohmann::json::array();
  CsvWriter csv("x_px,y_px,area_px,pieces");
  for (const ExtractedMark& m : ex.marks) {
    marks.push_back({{"x", m.centroid_px.x()}, {"y", m.centroid_px.y()}, {"area", m.area_px}});
    csv.number(m.centroid_px.x()).number(m.centroid_px.y()).integer(m.area_px).integer(m.pieces).end_row();
  }
  if (!a.out.empty()) write_file_atomic(a.out, csv.str());
  nlohmann::json summary = {{"count", ex.marks.size()},
                            {"labels", ex.labels},
                            {"dropped_bottom", ex.dropped_bottom},
                            {"dropped_circle", ex.dropped_circle},
                            {"dropped_border", ex.dropped_border},
                            {"dropped_small", ex.dropped_small},
                            {"merged", ex.merged}};
  if (json) {
    summary["marks"] = marks;
  } else if (!a.out.empty()) {
    summary["out"] = a.out;
  }
  print_summary(summary, json);
}

// ---- experiment -----------------------------------------------------------

struct ExperimentArgs {
  std::string out;
  bool no_frames = false;
  MarksExperimentOptions options;
};

nlohmann::json run_experiment(ExperimentArgs a) {
  a.options.keep_frames = !a.no_frames;
  check_output_dir(a.out);
  // The folder only once the options have been accepted: bad input writes nothing.
  const MarksExperiment e = run_marks_experiment(a.options);
  make_output_dir(a.out);
  // The frames, their settings and the validation appear together.
  OutputSet outputs;
  if (!a.no_frames) {
    make_output_dir((fs::path(a.out) / "frames").string());
    std::string settings = "file,EY,EZ,LY,LZ\n";
    for (const MarksFrame& f : e.frames) {
      const std::string name = frame_file_name(f.settings);
      write_image(outputs.add((fs::path(a.out) / "frames" / name).string()), f.image, {1, ""});
      settings += name + "," + settings_text(f.settings) + "\n";
    }
    outputs.write((fs::path(a.out) / "frames" / "settings.csv").string(), settings);
  }
  nlohmann::json summary = validation_summary(e.validation);
  nlohmann::json skipped = nlohmann::json::array();
  for (const auto& s : e.skipped) {
    skipped.push_back(
        {{"settings", settings_text(s)}, {"reason", "|L| >= 1: the lens on or beyond the screen (SPEC §3)"}});
  }
  summary["skipped_settings"] = skipped;
  summary["mode"] = a.options.direct ? "direct" : "stitched";
  summary["render_s"] = e.render_seconds;
  summary["stitch_s"] = e.stitch_seconds;
  summary["validate_s"] = e.validate_seconds;
  summary["out"] = a.out;
  write_validation(&outputs, a.out, e.validation, summary);
  outputs.commit();
  return summary;
}

// ---- validate -------------------------------------------------------------

struct ValidateArgs {
  std::string frames;
  std::string settings;
  std::string out;
  MarksValidationOptions options;
};

bool is_image_name(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".png" || ext == ".bmp" || ext == ".tif" || ext == ".tiff" || ext == ".ppm" || ext == ".pgm";
}

// The last four '_'-separated numbers of a file stem: frame_0.43_-0.28_0_-0.3.
bool settings_from_name(const std::string& stem, SweetSpotSettings* s) {
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t i = 0; i <= stem.size(); ++i) {
    if (i == stem.size() || stem[i] == '_') {
      parts.push_back(stem.substr(start, i - start));
      start = i + 1;
    }
  }
  if (parts.size() < 4) return false;
  double v[4];
  for (int k = 0; k < 4; ++k) {
    const std::string& t = parts[parts.size() - 4 + static_cast<size_t>(k)];
    char* end = nullptr;
    v[k] = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(v[k])) return false;
  }
  *s = {v[0], v[1], v[2], v[3]};
  return true;
}

nlohmann::json run_validate(const ValidateArgs& a) {
  check_output_dir(a.out);
  a.options.validate();
  std::error_code ec;
  if (!fs::is_directory(a.frames, ec)) throw InputError(a.frames, 0, "--frames", "no such folder");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(a.frames)) {
    if (e.is_regular_file() && is_image_name(e.path())) files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty())
    throw InputError(a.frames, 0, "--frames", "no image files (.png, .bmp, .tif) in this folder");
  std::vector<MarksFrame> frames;
  if (!a.settings.empty()) {
    const CsvFile csv = CsvFile::read(a.settings);
    csv.require_header({"file", "EY", "EZ", "LY", "LZ"});
    std::vector<char> used(files.size(), 0);
    for (const CsvRecord& r : csv.records()) {
      const std::string name = csv.text(r, 0);
      const auto it =
          std::find_if(files.begin(), files.end(), [&](const fs::path& p) { return p.filename() == name; });
      if (it == files.end()) {
        throw InputError(a.settings, r.line, "file", "'" + name + "' is not an image in " + a.frames);
      }
      if (used[static_cast<size_t>(it - files.begin())]) {
        throw InputError(a.settings, r.line, "file", "'" + name + "' is listed twice");
      }
      used[static_cast<size_t>(it - files.begin())] = 1;
      MarksFrame f;
      f.name = name;
      f.settings = {csv.number(r, 1), csv.number(r, 2), csv.number(r, 3), csv.number(r, 4)};
      try {
        f.settings.validate();
      } catch (const InputError& e) {
        throw InputError(a.settings, r.line, "EY,EZ,LY,LZ", e.message());
      }
      frames.push_back(f);
    }
    for (size_t i = 0; i < files.size(); ++i) {
      if (!used[i]) {
        throw InputError(a.settings, 0, "file",
                         "frame '" + files[i].filename().string() + "' has no row in the table");
      }
    }
  } else {
    for (const fs::path& p : files) {
      MarksFrame f;
      f.name = p.filename().string();
      if (!settings_from_name(p.stem().string(), &f.settings)) {
        throw InputError(
            p.string(), 0, "file name",
            "cannot read settings from the name: use <any>_EY_EZ_LY_LZ.png or give --settings S.csv");
      }
      frames.push_back(f);
    }
  }
  for (MarksFrame& f : frames) f.image = read_image((fs::path(a.frames) / f.name).string());
  const MarksValidation v = validate_marks(frames, a.options);
  make_output_dir(a.out);
  nlohmann::json summary = validation_summary(v);
  summary["out"] = a.out;
  OutputSet outputs;
  write_validation(&outputs, a.out, v, summary);
  outputs.commit();
  return summary;
}

}  // namespace

void add_marks_command(CLI::App& app) {
  CLI::App* marks = app.add_subcommand(
      "marks", "Mark extraction, label matching and validation of the sweet-spot model (SPEC §5)");
  marks->require_subcommand(1);

  auto [e, ex] = new_command<ExtractArgs>(*marks, "extract", kExtractHelp);
  e.option("--in", &ex->in, "A stitched frame (PNG, BMP, ...)")->required();
  e.option("--out", &ex->out, "Optional CSV x_px,y_px,area_px,pieces (written atomically)");
  add_extraction_flags(e, &ex->options);
  e.run(ex, [](auto& a, bool json) { run_extract(a, json); });

  auto [x, xp] = new_command<ExperimentArgs>(
      *marks, "experiment",
      "Render the corridor's cube faces once, stitch the frames of SPEC §5's sweeps, extract, match, predict "
      "with F from the all-zero frame and report (thesis section 4.2.2)");
  MarksExperimentOptions& o = xp->options;
  x.option("--out", &xp->out, "Folder for frames/, positions.csv, frames.csv, summary.json")->required();
  x.option("--face-px", &o.face_px, "Cube-face size", "face_px")->capture_default_str();
  x.option("--supersampling", &o.render.supersampling, "Rays per pixel side when rendering faces",
           "supersampling")
      ->capture_default_str();
  x.option("--eye-height", &o.corridor.eye_height_m, "Camera height above the floor (m)", "eye_height_m")
      ->capture_default_str();
  x.option("--first-mark", &o.corridor.first_mark_m,
           "Distance of each line's first mark from the corridor's near end (m)", "first_mark_m")
      ->capture_default_str();
  x.option("--mark-spacing", &o.corridor.mark_spacing_m, "Distance between marks along a line (m)",
           "mark_spacing_m")
      ->capture_default_str();
  x.option("--steps", &o.steps, "Steps of 0.1 each way per variable", "steps")->capture_default_str();
  x.flag("--direct", &o.direct, "Render frames straight from the rays instead of stitching faces");
  x.flag("--no-frames", &xp->no_frames, "Do not save the frames");
  add_extraction_flags(x, &o.validation.extraction);
  x.run(xp, [](auto& a, bool json) { print_summary(run_experiment(a), json); });

  auto [v, va] = new_command<ValidateArgs>(
      *marks, "validate",
      "Match and validate a folder of frames stitched by any stitcher: settings from file names "
      "(<any>_EY_EZ_LY_LZ.png) or a CSV file,EY,EZ,LY,LZ; needs the all-zero frame");
  v.option("--frames", &va->frames, "Folder of frames")->required();
  v.option("--settings", &va->settings, "CSV with columns file,EY,EZ,LY,LZ (one row per frame)");
  v.option("--out", &va->out, "Folder for positions.csv, frames.csv, summary.json")->required();
  v.option("--step", &va->options.step, "Settings step between neighbouring frames", "step")
      ->capture_default_str();
  add_extraction_flags(v, &va->options.extraction);
  v.run(va, [](auto& a, bool json) { print_summary(run_validate(a), json); });
}

}  // namespace dome::cli
