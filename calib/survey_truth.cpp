#include "calib/survey_truth.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "calib/calibrated_lens.h"
#include "projection/core/error.h"
#include "projection/core/json.h"

namespace dome {

std::optional<Eigen::Vector3d> TrueLens::ray_from_pixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d uv = frame_.normalised_from_pixel(pixel);
  if (uv.squaredNorm() > 1.0) return std::nullopt;
  const auto p = params_.parametric.to_array();
  Eigen::Vector2d ab = ab_from_ray(parametric_ray<double>(p.data(), uv.x(), uv.y()));
  const double amp = params_.defect_amplitude;
  const double du = uv.x() - 0.4, dv = uv.y() - 0.3;
  const double g = std::exp(-(du * du + dv * dv) / (2.0 * 0.12 * 0.12));
  ab.x() += amp * g;
  ab.y() -= 0.6 * amp * g;
  return ray_from_ab(ab);
}

const TrueSetup& SurveyTruth::setup(const std::string& name, const std::string& file) const {
  std::string known;
  for (const auto& s : setups) {
    if (s.name == name) return s;
    known += (known.empty() ? "" : ", ") + s.name;
  }
  throw InputError(file, 0, "setup", "unknown setup '" + name + "' (known: " + known + ")");
}

nlohmann::json to_json(const SurveyTruth& t) {
  nlohmann::json setups = nlohmann::json::array();
  for (const auto& s : t.setups) setups.push_back(to_json(s));
  return {{"format", "dome-survey-truth"},
          {"version", 1},
          {"frame", to_json(t.frame)},
          {"dome", {{"radius_m", t.radius_m}}},
          {"lens",
           {{"parametric", to_json(t.lens_params.parametric)},
            {"defect_amplitude", t.lens_params.defect_amplitude}}},
          {"setups", setups}};
}

SurveyTruth survey_truth_from_json(const JsonValue& j) {
  j.format_version("dome-survey-truth", 1, 1, "a survey truth file from `dome lens synth`");
  SurveyTruth t;
  t.frame = frame_geometry_from_json(j["frame"]);
  t.radius_m = j["dome"]["radius_m"].positive();
  t.lens_params.parametric = parametric_lens_from_json(j["lens"]["parametric"]);
  t.lens_params.defect_amplitude = j["lens"]["defect_amplitude"].number();
  t.setups = read_setups<TrueSetup>(j["setups"], setup_placement_from_json);
  return t;
}

SurveyTruth read_survey_truth(const std::string& path) {
  return survey_truth_from_json(JsonDocument::read(path).root());
}

}  // namespace dome
