// dome subject: a subject's dome settings from eye height (SPEC §6, §7b,
// §11; thesis section 4.4): optimised SPIClops settings, their error
// against the geometric settings', and the exact warp's error.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include "apps/dome/cli_common.h"
#include "apps/dome/commands.h"
#include "calib/lens_file.h"
#include "calib/synthetic_survey.h"
#include "optimise/mount_positions.h"
#include "optimise/subject_profile.h"
#include "optimise/subject_session.h"
#include "projection/atomic_file.h"
#include "projection/csv.h"
#include "projection/error.h"

namespace dome::cli {
namespace {

struct SubjectArgs {
  std::string lens;
  std::string setup;
  std::string truth;
  double bar = std::nan(""), rail = std::nan(""), pitch_deg = 0.0;
  double eye_height = std::nan("");
  double eye_distance = std::nan("");
  std::string profile;
  FrameGeometry frame;
  std::string sweep;
  std::string table;
  std::string marks_csv;
  std::string size_dir;
  std::string out;
  std::string method = "neldermead";
  double lost_penalty = 0.5;
  SubjectOptions options;
  bool json = false;
};

void check_frame(const FrameGeometry& expected, const FrameGeometry& got, const std::string& file) {
  if (got == expected) return;
  throw InputError(file, 0, "frame",
                   "the lens was calibrated for a " + std::to_string(got.width) + "x" + std::to_string(got.height) +
                       " frame (circle radius " + std::to_string(got.radius_px) + " px), not the " +
                       std::to_string(expected.width) + "x" + std::to_string(expected.height) +
                       " frame asked for: pass --width/--height/--circle-* to match, or use a lens file for this "
                       "frame");
}

std::string fmt(double v, const char* f = "%.17g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// Everything about the lens: the calibrated model and pose, and the truth
// when a truth file is given.
struct LensContext {
  SubjectInputs inputs;
  LensFile file;  // keeps the calibrated lens alive
};

LensContext load_lens(const SubjectArgs& a, const DomeProfile& profile) {
  LensContext c;
  c.inputs.profile = profile;
  const bool mount = std::isfinite(a.bar) || std::isfinite(a.rail);
  if (mount == !a.setup.empty()) {
    throw InputError("", 0, "--setup", "give either --setup NAME (a survey setup of --lens) or the mount readings "
                                       "--bar M --rail M [--pitch DEG]");
  }
  if (mount && !(std::isfinite(a.bar) && std::isfinite(a.rail))) {
    throw InputError("", 0, std::isfinite(a.bar) ? "--rail" : "--bar", "mount readings need both --bar and --rail");
  }
  if (!a.lens.empty()) {
    c.file = read_lens_file(a.lens);
    check_frame(a.frame, c.file.frame, a.lens);
    if (std::abs(c.file.dome_radius_m - profile.radius_m) > 1e-9) {
      throw InputError(a.lens, 0, "dome.radius_m",
                       "the lens was calibrated in a dome of radius " + std::to_string(c.file.dome_radius_m) +
                           " m, the profile's is " + std::to_string(profile.radius_m) + " m");
    }
    c.inputs.lens = c.file.lens;
  } else if (!mount) {
    throw InputError("", 0, "--lens", "--setup needs the lens file that holds the setup (--lens L.json)");
  } else {
    c.inputs.lens = std::make_shared<IdealLensModel>(a.frame);
  }
  if (mount) {
    c.inputs.pose = lens_pose_from_mount(profile, a.bar, a.rail, a.pitch_deg);
  } else {
    c.inputs.pose = c.file.setup(a.setup).pose;
  }
  if (!a.truth.empty()) {
    const SurveyTruth truth = read_survey_truth(a.truth);
    check_frame(c.inputs.lens->frame(), truth.frame, a.truth);
    c.inputs.true_lens = truth.lens();
    if (mount) throw InputError(a.truth, 0, "setup", "a truth file judges survey setups: use --setup with --truth");
    c.inputs.true_pose = truth.setup(a.setup, a.truth).pose;
  }
  c.inputs.objective.lost_penalty_rad = a.lost_penalty;
  return c;
}

nlohmann::json summary_of(const SubjectReport& r, double elapsed_ms) {
  const auto& res = r.result;
  return {{"EY", res.rounded.ey},
          {"EZ", res.rounded.ez},
          {"LY", res.rounded.ly},
          {"LZ", res.rounded.lz},
          {"mean_error_rad", res.optimum_rounded.mean_error_rad},
          {"lost", res.optimum_rounded.lost},
          {"geometric_error_rad", res.at_geometric.mean_error_rad},
          {"geometric_lost", res.at_geometric.lost},
          {"exact_error_rad", r.exact_error_rad()},
          {"exact_error_judged_by", r.truth_known ? "truth" : "model"},
          {"settings_full", {res.settings.ey, res.settings.ez, res.settings.ly, res.settings.lz}},
          {"mean_error_full_rad", res.optimum.mean_error_rad},
          {"geometric_settings", {res.geometric.ey, res.geometric.ez, res.geometric.ly, res.geometric.lz}},
          {"landmarks", r.landmarks.size()},
          {"truth_known", r.truth_known},
          {"geometric_error_truth_rad", r.truth_known ? nlohmann::json(r.geometric_judged.mean_error_rad) : nullptr},
          {"optimised_error_truth_rad", r.truth_known ? nlohmann::json(r.optimised_judged.mean_error_rad) : nullptr},
          {"exact_error_model_rad", r.exact_model.mean_error_rad},
          {"eye_m", {r.eye_m.x(), r.eye_m.y(), r.eye_m.z()}},
          {"evaluations", res.evaluations},
          {"stop_reason", res.stop_reason},
          {"elapsed_ms", elapsed_ms}};
}

std::string marks_csv(const SubjectReport& r) {
  std::string s = "id,desired_az,desired_el,geometric_az,geometric_el,optimised_az,optimised_el,exact_az,exact_el\n";
  const auto cell = [](const LandmarkObservation& o, std::string* out) {
    if (o.observed) {
      *out += "," + fmt(o.observed->azimuth, "%.9g") + "," + fmt(o.observed->elevation, "%.9g");
    } else {
      *out += ",,";
    }
  };
  for (size_t i = 0; i < r.landmarks.size(); ++i) {
    s += std::to_string(r.landmarks[i].id) + "," + fmt(r.landmarks[i].desired.azimuth, "%.9g") + "," +
         fmt(r.landmarks[i].desired.elevation, "%.9g");
    cell(r.geometric_judged.marks[i], &s);
    cell(r.optimised_judged.marks[i], &s);
    cell(r.exact_judged.marks[i], &s);
    s += "\n";
  }
  return s;
}

// "A:B:S" -> levels A, A+S, ..., B.
std::vector<double> parse_sweep(const std::string& text) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ':')) {
    double x = 0;
    if (!parse_finite_double(item, &x)) v.clear(), v.push_back(std::nan(""));
    v.push_back(x);
  }
  if (v.size() != 3 || !std::isfinite(v[0]) || !(v[2] > 0) || v[1] < v[0]) {
    throw InputError("", 0, "--sweep", "expected FROM:TO:STEP eye levels in metres (e.g. 0.5:1.4:0.1), got '" +
                                           text + "'");
  }
  std::vector<double> levels;
  for (int k = 0; v[0] + k * v[2] <= v[1] + 1e-9; ++k) levels.push_back(std::round((v[0] + k * v[2]) * 1e6) / 1e6);
  return levels;
}

void run_subject_command(SubjectArgs a) {
  a.frame.validate();
  const DomeProfile profile = a.profile.empty() ? DomeProfile{} : read_dome_profile(a.profile);
  if (!std::isfinite(a.eye_distance)) a.eye_distance = profile.eye_behind_lens_m;
  if (a.method == "neldermead") {
    a.options.method = SubjectMethod::kNelderMead;
  } else if (a.method == "sbplx") {
    a.options.method = SubjectMethod::kSubplex;
  } else {
    throw InputError("", 0, "--method", "expected neldermead or sbplx, got '" + a.method + "'");
  }
  if (!(a.lost_penalty >= 0) || !std::isfinite(a.lost_penalty)) {
    throw InputError("", 0, "--lost-penalty", "must be a non-negative angle in rad");
  }
  LensContext lens = load_lens(a, profile);
  lens.inputs.eye_distance_m = a.eye_distance;

  if (!a.sweep.empty()) {
    // Settings against eye level (the thesis's 0.5-1.4 m range).
    const auto levels = parse_sweep(a.sweep);
    std::string csv =
        "eye_level_m,EY,EZ,LY,LZ,EY_full,EZ_full,LY_full,LZ_full,EY_geometric,EZ_geometric,LY_geometric,"
        "LZ_geometric,mean_error_rad,lost,geometric_error_rad,geometric_lost,exact_error_rad,"
        "optimised_error_truth_rad,geometric_error_truth_rad,landmarks,elapsed_ms\n";
    nlohmann::json rows = nlohmann::json::array();
    std::vector<SubjectReport> reports;
    for (const double level : levels) {
      lens.inputs.eye_level_m = level;
      const auto t0 = std::chrono::steady_clock::now();
      const SubjectReport r = run_subject(lens.inputs, a.options);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      const auto& s = r.result;
      csv += fmt(level, "%.6g");
      for (const auto* set : {&s.rounded, &s.settings, &s.geometric}) {
        for (const double x : {set->ey, set->ez, set->ly, set->lz}) csv += "," + fmt(x, "%.9g");
      }
      csv += "," + fmt(s.optimum_rounded.mean_error_rad, "%.9g") + "," + std::to_string(s.optimum_rounded.lost) +
             "," + fmt(s.at_geometric.mean_error_rad, "%.9g") + "," + std::to_string(s.at_geometric.lost) + "," +
             fmt(r.exact_error_rad(), "%.9g") + "," +
             (r.truth_known ? fmt(r.optimised_judged.mean_error_rad, "%.9g") : std::string()) + "," +
             (r.truth_known ? fmt(r.geometric_judged.mean_error_rad, "%.9g") : std::string()) + "," +
             std::to_string(r.landmarks.size()) + "," + fmt(ms, "%.3f") + "\n";
      nlohmann::json row = summary_of(r, ms);
      row["eye_level_m"] = level;
      rows.push_back(row);
    }
    if (!a.table.empty()) write_file_atomic(a.table, csv);
    if (a.json) {
      std::cout << nlohmann::json{{"rows", rows}}.dump() << "\n";
    } else {
      std::printf("%-6s %6s %6s %6s %6s %12s %12s %12s\n", "eye m", "EY", "EZ", "LY", "LZ", "error rad",
                  "geometric", "exact");
      for (const auto& row : rows) {
        std::printf("%-6.2f %6.2f %6.2f %6.2f %6.2f %12.6f %12.6f %12.6f\n", row["eye_level_m"].get<double>(),
                    row["EY"].get<double>(), row["EZ"].get<double>(), row["LY"].get<double>(),
                    row["LZ"].get<double>(), row["mean_error_rad"].get<double>(),
                    row["geometric_error_rad"].get<double>(), row["exact_error_rad"].get<double>());
      }
    }
    return;
  }

  if (!std::isfinite(a.eye_height)) throw InputError("", 0, "--eye-height", "required (eye level above the floor, m)");
  lens.inputs.eye_level_m = a.eye_height;
  const auto t0 = std::chrono::steady_clock::now();
  const SubjectReport r = run_subject(lens.inputs, a.options);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  if (!a.marks_csv.empty()) write_file_atomic(a.marks_csv, marks_csv(r));
  if (!a.size_dir.empty()) {
    const SizeTables t = subject_size_tables(lens.inputs, r, SizeOptions{});
    write_file_atomic(a.size_dir + "/table_4_1.csv", size_rows_csv(t.sizes));
    write_file_atomic(a.size_dir + "/table_4_2.csv", size_rows_csv(t.distances));
    const std::string judged = r.truth_known ? " (judged by the true lens)" : " (judged by the calibrated model)";
    write_file_atomic(a.size_dir + "/tables.txt",
                      size_rows_text(t.sizes, "Table 4.1: estimated dimensions at known distances" + judged) + "\n" +
                          size_rows_text(t.distances, "Table 4.2: estimated distances for known dimensions" + judged));
  }
  if (!a.out.empty()) {
    SubjectProfile p;
    p.eye_level_m = a.eye_height;
    p.eye_distance_m = a.eye_distance;
    p.lens_file = a.lens;
    p.setup = a.setup;
    if (std::isfinite(a.bar)) p.mount = MountReadings{a.bar, a.rail, a.pitch_deg};
    p.settings = r.result.rounded;
    p.settings_full = r.result.settings;
    p.mean_error_rad = r.result.optimum_rounded.mean_error_rad;
    p.lost = r.result.optimum_rounded.lost;
    p.geometric_error_rad = r.result.at_geometric.mean_error_rad;
    p.exact_error_rad = r.exact_error_rad();
    write_subject_profile(a.out, p);
  }
  print_summary(summary_of(r, ms), a.json);
}

}  // namespace

void add_subject_command(CLI::App& app) {
  auto args = std::make_shared<SubjectArgs>();
  CLI::App* cmd = app.add_subcommand(
      "subject",
      "A subject's SPIClops settings EY,EZ,LY,LZ from eye height (thesis section 4.4): Nelder-Mead over the "
      "corridor landmarks through the calibrated lens, from the geometric settings; also the exact warp's error");
  cmd->add_option("--lens", args->lens, "Lens file from `dome lens fit` (without it, mount mode uses the ideal lens)");
  cmd->add_option("--setup", args->setup, "Survey setup of the lens file whose refined pose places the lens");
  cmd->add_option("--bar", args->bar, "Mount: projector bar reading (m), instead of --setup");
  cmd->add_option("--rail", args->rail, "Mount: rail reading (m)");
  cmd->add_option("--pitch", args->pitch_deg, "Mount: projector pitch from the protractor (deg, + raises the axis)")
      ->capture_default_str();
  cmd->add_option("--eye-height", args->eye_height, "Subject's eye level above the floor (m)");
  cmd->add_option("--eye-distance", args->eye_distance,
                  "Eye behind the lens (m); default the profile's eye_behind_lens_m (0.30)");
  cmd->add_option("--profile", args->profile, "Dome profile JSON (default: the VisionStation, testdata/visionstation.json)");
  cmd->add_option("--truth", args->truth,
                  "Synthetic survey truth.json: judge every drawing against the true lens and pose");
  cmd->add_option("--width", args->frame.width, "Frame width the settings are for (px)")->capture_default_str();
  cmd->add_option("--height", args->frame.height, "Frame height (px)")->capture_default_str();
  cmd->add_option("--circle-cx", args->frame.centre_x_px, "Image-circle centre x (px)")->capture_default_str();
  cmd->add_option("--circle-cy", args->frame.centre_y_px, "Image-circle centre y from the top (px)")
      ->capture_default_str();
  cmd->add_option("--circle-radius", args->frame.radius_px, "Image-circle radius (px)")->capture_default_str();
  cmd->add_option("--sweep", args->sweep, "Eye levels FROM:TO:STEP (m), e.g. 0.5:1.4:0.1, instead of --eye-height");
  cmd->add_option("--table", args->table, "With --sweep: write settings against eye level as CSV");
  cmd->add_option("--marks-csv", args->marks_csv,
                  "Write desired and observed landmark angles (geometric, optimised, exact) as CSV (Fig. 4.17)");
  cmd->add_option("--size-dir", args->size_dir,
                  "Write Tables 4.1 and 4.2 through the pipeline (table_4_1.csv, table_4_2.csv, tables.txt) into "
                  "this existing folder");
  cmd->add_option("--out", args->out, "Save the subject profile (JSON)");
  cmd->add_option("--method", args->method, "NLopt method: neldermead (LN_NELDERMEAD) or sbplx (LN_SBPLX)")
      ->capture_default_str();
  cmd->add_option("--starts", args->options.starts, "Deterministic starts (geometric + offsets)")
      ->capture_default_str();
  cmd->add_option("--lost-penalty", args->lost_penalty, "Cost of a lost mark (rad)")->capture_default_str();
  add_json_flag(*cmd, &args->json);
  cmd->callback([args] { run_subject_command(*args); });
}

}  // namespace dome::cli
