#include "calib/survey_adjustment.h"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <nanoflann.hpp>
#include <nlohmann/json.hpp>

#include "calib/lens_evaluation.h"
#include "calib/survey_residuals.h"
#include "projection/angles.h"
#include "projection/core/error.h"
#include "projection/sphere.h"
#include "projection/core/units.h"

namespace dome {

namespace {

void tangent_basis(const Eigen::Vector3d& d, Eigen::Vector3d* e1, Eigen::Vector3d* e2) {
  // e1 horizontal (azimuth direction), e2 completes: elevation direction.
  Eigen::Vector3d h = Eigen::Vector3d::UnitY().cross(d);
  if (h.norm() < 1e-9) h = Eigen::Vector3d::UnitX();
  *e1 = h.normalized();
  *e2 = d.cross(*e1).normalized();
}

struct SetupBlocks {
  double pos[3], ang[3], theo[3];
};

LensPose pose_of(const SetupBlocks& b) {
  LensPose p;
  p.position_m = {b.pos[0], b.pos[1], b.pos[2]};
  p.pitch_rad = b.ang[0];
  p.roll_rad = b.ang[1];
  p.yaw_rad = b.ang[2];
  return p;
}

// Angle (rad) between a reading's direction and the one predicted from a lens ray.
std::optional<double> reading_error(const SurveyReading& r, const Eigen::Vector3d& lens_ray, const LensPose& pose,
                                    const Eigen::Vector3d& theo, double radius) {
  const Eigen::Vector3d d = pose.dome_from_lens() * lens_ray;
  const Eigen::Vector3d p = pose.position_m + ray_sphere_exit_inside(pose.position_m, d, radius) * d;
  return angle_between(p - theo, direction_from_azel(r.azimuth_rad, r.elevation_rad));
}

Eigen::Vector2d tangent_residual(const SurveyReading& r, const Eigen::Vector3d& lens_ray, const LensPose& pose,
                                 const Eigen::Vector3d& theo, double radius) {
  const Eigen::Vector3d dr = direction_from_azel(r.azimuth_rad, r.elevation_rad);
  Eigen::Vector3d e1, e2;
  tangent_basis(dr, &e1, &e2);
  const Eigen::Vector3d d = pose.dome_from_lens() * lens_ray;
  const Eigen::Vector3d p = pose.position_m + ray_sphere_exit_inside(pose.position_m, d, radius) * d;
  const Eigen::Vector3d w = (p - theo).normalized();
  return {w.dot(e1), w.dot(e2)};
}

struct Cloud {
  const std::vector<Eigen::Vector2d>* pts;
  size_t kdtree_get_point_count() const { return pts->size(); }
  double kdtree_get_pt(size_t i, size_t d) const { return (*pts)[i][static_cast<int>(d)]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};
using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 2, size_t>;

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0));
  return v[k];
}

}  // namespace

std::optional<Eigen::Vector3d> lens_ray_of_reading(const SurveyReading& r, const LensPose& pose,
                                                   const Eigen::Vector3d& theodolite_m, double radius_m) {
  const Eigen::Vector3d dir = direction_from_azel(r.azimuth_rad, r.elevation_rad);
  const auto t = ray_sphere_exit(theodolite_m, dir, radius_m);
  if (!t) return std::nullopt;
  const Eigen::Vector3d p = theodolite_m + *t * dir;
  return (pose.dome_from_lens().transpose() * (p - pose.position_m)).normalized();
}

void LensFitOptions::validate() const {
  auto fail = [](const char* field, const char* message) { throw InputError("", 0, field, message); };
  if (n < 6) fail("n", "N must be at least 6 (a quadratic has 6 coefficients)");
  if (!(reading_sigma_arcsec > 0)) fail("reading_sigma_arcsec", "must be positive");
  if (!(prior_position_mm >= 0)) fail("prior_position_mm", "prior sigmas must be >= 0 (0: the reading is exact)");
  if (!(prior_angle_deg >= 0)) fail("prior_angle_deg", "prior sigmas must be >= 0 (0: the reading is exact)");
  if (!(robust_loss_mrad >= 0)) fail("robust_loss_mrad", "must be >= 0 (0: plain least squares)");
  if (!(outlier_mrad >= 0)) fail("outlier_mrad", "must be >= 0 (0: never flag)");
  if (!(correction_prior > 0)) fail("correction_prior", "must be positive");
  if (max_iterations < 1) fail("max_iterations", "must be at least 1");
}

LensFitResult fit_lens(const Survey& survey, const LensFitOptions& o) {
  o.validate();
  const auto start = std::chrono::steady_clock::now();
  const size_t ns = survey.setups.size();
  const FrameGeometry& frame = survey.frame;
  const double sigma_read = o.reading_sigma_arcsec * kArcsec;
  std::vector<std::vector<bool>> outlier(ns);
  for (size_t s = 0; s < ns; ++s) outlier[s].assign(survey.setups[s].readings.size(), false);

  ParametricLensParams ideal;
  std::array<double, ParametricLensParams::kSize> lens = ideal.to_array();
  std::array<double, kCorrectionSize> corr{};
  std::vector<SetupBlocks> blocks(ns);
  LensFitResult result;
  ceres::Solver::Summary summary;

  auto init_blocks = [&] {
    lens = ideal.to_array();
    corr.fill(0.0);
    for (size_t s = 0; s < ns; ++s) {
      const SurveySetup& st = survey.setups[s];
      for (int k = 0; k < 3; ++k) {
        blocks[s].pos[k] = st.lens_m[k];
        blocks[s].theo[k] = st.theodolite_m[k];
      }
      blocks[s].ang[0] = st.lens_pitch_rad;
      blocks[s].ang[1] = st.lens_roll_rad;
      blocks[s].ang[2] = st.lens_yaw_rad;
    }
  };

  // Builds the problem with the current outlier flags and solves it.
  auto solve = [&](ceres::Problem* problem) {
    ceres::Problem::Options unused;
    (void)unused;
    for (size_t s = 0; s < ns; ++s) {
      const SurveySetup& st = survey.setups[s];
      for (size_t i = 0; i < st.readings.size(); ++i) {
        if (outlier[s][i]) continue;
        const SurveyReading& r = st.readings[i];
        const Eigen::Vector2d uv = frame.normalised_from_pixel(r.pixel);
        ReadingResidual* f = new ReadingResidual{uv.x(), uv.y(), survey.radius_m, 1.0 / sigma_read, {}, {}};
        tangent_basis(direction_from_azel(r.azimuth_rad, r.elevation_rad), &f->e1, &f->e2);
        ceres::LossFunction* loss =
            o.robust_loss_mrad > 0.0 ? new ceres::CauchyLoss(o.robust_loss_mrad * 1e-3 / sigma_read) : nullptr;
        problem->AddResidualBlock(
            new ceres::AutoDiffCostFunction<ReadingResidual, 2, 7, kCorrectionSize, 3, 3, 3>(f), loss, lens.data(),
            corr.data(), blocks[s].pos, blocks[s].ang, blocks[s].theo);
      }
      const double sp = o.prior_position_mm * 1e-3, sa = o.prior_angle_deg * kDeg;
      auto prior = [&](double* x, const Eigen::Vector3d& nominal, double sigma) {
        if (!o.adjust || sigma <= 0.0) {
          problem->SetParameterBlockConstant(x);
          return;
        }
        problem->AddResidualBlock(
            new ceres::AutoDiffCostFunction<PriorResidual, 3, 3>(
                new PriorResidual{nominal, Eigen::Vector3d::Constant(1.0 / sigma)}),
            nullptr, x);
      };
      prior(blocks[s].pos, st.lens_m, sp);
      prior(blocks[s].theo, st.theodolite_m, sp);
      prior(blocks[s].ang, Eigen::Vector3d(st.lens_pitch_rad, st.lens_roll_rad, st.lens_yaw_rad), sa);
    }
    if (o.shared_correction && o.parametric) {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<CorrectionPrior, kCorrectionSize, kCorrectionSize>(
                                    new CorrectionPrior{1.0 / o.correction_prior}),
                                nullptr, corr.data());
    } else {
      problem->SetParameterBlockConstant(corr.data());
    }
    if (!o.parametric) {
      problem->SetParameterBlockConstant(lens.data());
    } else {
      problem->SetParameterLowerBound(lens.data(), 6, 0.5);  // aspect
      problem->SetParameterUpperBound(lens.data(), 6, 2.0);
    }
    if (!o.parametric && !o.adjust) return;  // nothing to solve
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = o.max_iterations;
    so.function_tolerance = 1e-12;
    so.parameter_tolerance = 1e-12;
    so.num_threads = 1;
    ceres::Solve(so, problem, &summary);
    if (!summary.IsSolutionUsable()) throw std::runtime_error("lens fit: Ceres failed: " + summary.BriefReport());
    result.iterations += static_cast<int>(summary.iterations.size());
  };

  // Flags readings whose residual breaks from their neighbours' (same setup).
  auto flag_outliers = [&]() {
    bool changed = false;
    const ParametricLens plens(frame, ParametricLensParams::from_array(lens.data()));
    for (size_t s = 0; s < ns; ++s) {
      const SurveySetup& st = survey.setups[s];
      const LensPose pose = pose_of(blocks[s]);
      const Eigen::Vector3d theo(blocks[s].theo[0], blocks[s].theo[1], blocks[s].theo[2]);
      std::vector<Eigen::Vector2d> res(st.readings.size()), px(st.readings.size());
      for (size_t i = 0; i < st.readings.size(); ++i) {
        px[i] = st.readings[i].pixel;
        const Eigen::Vector2d uv = frame.normalised_from_pixel(px[i]);
        res[i] = tangent_residual(st.readings[i], survey_lens_ray<double>(lens.data(), corr.data(), uv.x(), uv.y()), pose,
                                  theo, survey.radius_m);
      }
      const Cloud cloud{&px};
      Tree tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
      tree.buildIndex();
      const size_t k = std::min<size_t>(9, px.size());
      std::vector<size_t> idx(k);
      std::vector<double> d2(k);
      for (size_t i = 0; i < px.size(); ++i) {
        tree.knnSearch(px[i].data(), k, idx.data(), d2.data());
        std::vector<double> a, b;
        for (size_t m = 0; m < k; ++m) {
          if (idx[m] == i || outlier[s][idx[m]]) continue;
          a.push_back(res[idx[m]].x());
          b.push_back(res[idx[m]].y());
        }
        if (a.size() < 3) continue;
        const double dev = std::hypot(res[i].x() - median(a), res[i].y() - median(b));
        const bool flag = o.outlier_mrad > 0.0 && dev > o.outlier_mrad * 1e-3;
        if (flag && !outlier[s][i]) {
          outlier[s][i] = true;
          changed = true;
        }
      }
    }
    return changed;
  };

  init_blocks();
  {
    ceres::Problem problem;
    solve(&problem);
  }
  for (int round = 0; round < 3 && flag_outliers(); ++round) {
    init_blocks();
    ceres::Problem problem;
    solve(&problem);
  }
  // Final problem again for the covariance (the solve above left its problem).
  ceres::Problem problem;
  {
    const int it = result.iterations;
    solve(&problem);
    result.iterations = it + static_cast<int>(summary.iterations.size());
  }
  result.ceres_report = summary.BriefReport();
  result.parametric = ParametricLensParams::from_array(lens.data());
  const ParametricLens plens(frame, result.parametric);

  // Refined rays -> LWM control points (pixels read in several setups are averaged).
  std::map<std::pair<double, double>, std::pair<Eigen::Vector2d, int>> merged;
  std::vector<std::vector<Eigen::Vector2d>> setup_px(ns), setup_ab(ns);
  double chi2 = 0.0;
  int m_obs = 0;
  for (size_t s = 0; s < ns; ++s) {
    const SurveySetup& st = survey.setups[s];
    const LensPose pose = pose_of(blocks[s]);
    const Eigen::Vector3d theo(blocks[s].theo[0], blocks[s].theo[1], blocks[s].theo[2]);
    for (size_t i = 0; i < st.readings.size(); ++i) {
      const SurveyReading& r = st.readings[i];
      ReadingFit f;
      f.setup = static_cast<int>(s);
      f.line = r.line;
      f.pixel = r.pixel;
      f.outlier = outlier[s][i];
      const auto ray = lens_ray_of_reading(r, pose, theo, survey.radius_m);
      if (!ray) throw InputError(st.points_path, r.line, "azimuth_deg", "the reading's ray misses the dome");
      f.ab = ab_from_ray(*ray);
      const Eigen::Vector3d pray = plens.ray_from_normalised(frame.normalised_from_pixel(r.pixel));
      f.residual_mrad = *reading_error(r, pray, pose, theo, survey.radius_m) * 1e3;
      if (!f.outlier) {
        auto& e = merged.try_emplace({r.pixel.x(), r.pixel.y()}, Eigen::Vector2d::Zero(), 0).first->second;
        e.first += f.ab;
        e.second += 1;
        setup_px[s].push_back(r.pixel);
        setup_ab[s].push_back(f.ab);
        const double rr = f.residual_mrad * 1e-3 / sigma_read;
        chi2 += rr * rr;
        m_obs += 2;
      } else {
        ++result.outliers;
      }
      result.readings.push_back(f);
    }
  }
  std::vector<Eigen::Vector2d> cpx, cab;
  for (const auto& [key, e] : merged) {
    cpx.emplace_back(key.first, key.second);
    cab.push_back(e.first / e.second);
  }
  if (static_cast<int>(cpx.size()) < o.n)
    throw InputError(survey.path, 0, "setups",
                     std::to_string(cpx.size()) + " usable readings after outliers; need at least N = " +
                         std::to_string(o.n));
  std::shared_ptr<const CalibratedLens> calibrated;
  try {
    calibrated = std::make_shared<CalibratedLens>(frame, result.parametric, cpx, cab, o.n, o.residual_of_parametric);
  } catch (const std::invalid_argument& e) {
    throw InputError(survey.path, 0, "setups", std::string(e.what()) + "; add readings or lower --n");
  }
  result.model = o.lwm ? std::static_pointer_cast<const LensModel>(calibrated)
                       : std::static_pointer_cast<const LensModel>(std::make_shared<ParametricLens>(plens));

  // Residuals with the calibrated lens.
  double sum2 = 0.0, psum2 = 0.0;
  int used = 0;
  for (auto& f : result.readings) {
    const SurveySetup& st = survey.setups[f.setup];
    const SetupBlocks& b = blocks[f.setup];
    const SurveyReading* r = nullptr;
    for (const auto& rr : st.readings)
      if (rr.line == f.line) r = &rr;
    const auto ray = result.model->ray_from_pixel(f.pixel);
    if (ray)
      f.lwm_residual_mrad =
          *reading_error(*r, *ray, pose_of(b), Eigen::Vector3d(b.theo[0], b.theo[1], b.theo[2]), survey.radius_m) * 1e3;
    if (f.outlier) continue;
    sum2 += f.lwm_residual_mrad * f.lwm_residual_mrad;
    psum2 += f.residual_mrad * f.residual_mrad;
    ++used;
  }
  result.train_rms_mrad = std::sqrt(sum2 / std::max(1, used));
  result.parametric_rms_mrad = std::sqrt(psum2 / std::max(1, used));

  // Both setups must describe the same lens: per-setup LWMs, compared where both have rays.
  if (ns >= 2) {
    std::vector<std::unique_ptr<CalibratedLens>> per;
    for (size_t s = 0; s < ns; ++s) {
      if (static_cast<int>(setup_px[s].size()) < o.n) continue;
      try {
        per.push_back(std::make_unique<CalibratedLens>(frame, result.parametric, setup_px[s], setup_ab[s], o.n,
                                                       o.residual_of_parametric));
      } catch (const std::invalid_argument&) {
      }
    }
    std::vector<double> diffs;
    for (const auto& px : held_out_pixels(frame, 16)) {
      std::vector<Eigen::Vector3d> rays;
      for (const auto& l : per)
        if (auto r = l->ray_from_pixel(px)) rays.push_back(*r);
      if (rays.size() < 2 || rays.size() != per.size()) continue;
      for (size_t k = 1; k < rays.size(); ++k) diffs.push_back(angle_between(rays[0], rays[k]) * 1e3);
    }
    result.consistency_pixels = static_cast<int>(diffs.size());
    if (!diffs.empty()) {
      double s = 0.0;
      for (double d : diffs) s += d;
      result.setup_consistency_mrad = s / diffs.size();
      result.setup_consistency_p95_mrad = percentile(diffs, 0.95);
    }
  }

  // Pose uncertainties.
  const int n_params = 7 * o.parametric + static_cast<int>(ns) * 9 * o.adjust;
  const double red_chi2 = m_obs > n_params ? chi2 / (m_obs - n_params) : 1.0;
  const double scale = std::sqrt(std::max(1.0, red_chi2));
  std::vector<std::array<double, 9>> sig(ns);
  for (auto& a : sig) a.fill(0.0);
  bool cov_ok = false;
  if (o.covariance && o.adjust) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (size_t s = 0; s < ns; ++s)
      for (const double* x : {blocks[s].pos, blocks[s].ang, blocks[s].theo})
        if (!problem.IsParameterBlockConstant(const_cast<double*>(x))) pairs.emplace_back(x, x);
    if (!pairs.empty() && cov.Compute(pairs, &problem)) {
      cov_ok = true;
      for (size_t s = 0; s < ns; ++s) {
        const double* xs[3] = {blocks[s].pos, blocks[s].ang, blocks[s].theo};
        for (int b = 0; b < 3; ++b) {
          if (problem.IsParameterBlockConstant(const_cast<double*>(xs[b]))) continue;
          double c[9];
          cov.GetCovarianceBlock(xs[b], xs[b], c);
          for (int k = 0; k < 3; ++k) sig[s][3 * b + k] = std::sqrt(std::max(0.0, c[4 * k])) * scale;
        }
      }
    }
  }

  // The lens file.
  LensFile& lf = result.lens;
  lf.frame = frame;
  lf.dome_radius_m = survey.radius_m;
  lf.lens = calibrated;
  for (size_t s = 0; s < ns; ++s) {
    const SurveySetup& st = survey.setups[s];
    LensSetup ls;
    ls.name = st.name;
    ls.pose = pose_of(blocks[s]);
    ls.theodolite_m = {blocks[s].theo[0], blocks[s].theo[1], blocks[s].theo[2]};
    ls.nominal_pose = st.nominal_pose();
    ls.nominal_theodolite_m = st.theodolite_m;
    ls.sigma_lens_m = {sig[s][0], sig[s][1], sig[s][2]};
    ls.sigma_pitch_rad = sig[s][3];
    ls.sigma_roll_rad = sig[s][4];
    ls.sigma_yaw_rad = sig[s][5];
    ls.sigma_theodolite_m = {sig[s][6], sig[s][7], sig[s][8]};
    double s2 = 0.0;
    for (const auto& f : result.readings) {
      if (f.setup != static_cast<int>(s)) continue;
      if (f.outlier) {
        ++ls.outliers;
        continue;
      }
      ++ls.points;
      s2 += f.residual_mrad * f.residual_mrad;
    }
    ls.rms_mrad = std::sqrt(s2 / std::max(1, ls.points));
    lf.setups.push_back(ls);
  }
  result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.covariance_ok = cov_ok;
  result.reduced_chi2 = red_chi2;
  lf.statistics = result.summary();
  return result;
}

nlohmann::json LensFitResult::summary() const {
  nlohmann::json setups = nlohmann::json::array();
  for (const auto& s : lens.setups) {
    const Eigen::Vector3d dl = (s.pose.position_m - s.nominal_pose.position_m) * 1e3;
    const Eigen::Vector3d dt = (s.theodolite_m - s.nominal_theodolite_m) * 1e3;
    setups.push_back({{"name", s.name},
                      {"points", s.points},
                      {"outliers", s.outliers},
                      {"rms_mrad", s.rms_mrad},
                      {"lens_shift_mm", {dl.x(), dl.y(), dl.z()}},
                      {"theodolite_shift_mm", {dt.x(), dt.y(), dt.z()}},
                      {"pitch_change_deg", (s.pose.pitch_rad - s.nominal_pose.pitch_rad) / kDeg},
                      {"roll_deg", s.pose.roll_rad / kDeg},
                      {"yaw_deg", s.pose.yaw_rad / kDeg},
                      {"sigma_lens_mm", {s.sigma_lens_m.x() * 1e3, s.sigma_lens_m.y() * 1e3, s.sigma_lens_m.z() * 1e3}},
                      {"sigma_theodolite_mm",
                       {s.sigma_theodolite_m.x() * 1e3, s.sigma_theodolite_m.y() * 1e3, s.sigma_theodolite_m.z() * 1e3}},
                      {"sigma_pitch_deg", s.sigma_pitch_rad / kDeg},
                      {"sigma_roll_deg", s.sigma_roll_rad / kDeg},
                      {"sigma_yaw_deg", s.sigma_yaw_rad / kDeg}});
  }
  nlohmann::json flagged = nlohmann::json::array();
  for (const auto& r : readings)
    if (r.outlier)
      flagged.push_back({{"setup", lens.setups.at(r.setup).name},
                         {"line", r.line},
                         {"x_px", r.pixel.x()},
                         {"y_px", r.pixel.y()},
                         {"residual_mrad", r.residual_mrad}});
  return {{"train_rms_mrad", train_rms_mrad},
          {"parametric_rms_mrad", parametric_rms_mrad},
          {"setup_consistency_mrad", setup_consistency_mrad},
          {"setup_consistency_p95_mrad", setup_consistency_p95_mrad},
          {"consistency_pixels", consistency_pixels},
          {"points", static_cast<int>(readings.size()) - outliers},
          {"control_points", lens.lens ? static_cast<int>(lens.lens->control_pixels().size()) : 0},
          {"outliers", outliers},
          {"flagged", flagged},
          {"parametric", to_json(parametric)},
          {"setups", setups},
          {"reduced_chi2", reduced_chi2},
          {"covariance", covariance_ok},
          {"iterations", iterations},
          {"solve_seconds", solve_seconds},
          {"ceres", ceres_report}};
}

}  // namespace dome
