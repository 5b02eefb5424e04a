// planToJsonText (program/plan_json.hpp), what POST /api/plan answers: the samples written as
// text agree with the planner's samples, exactly at full precision and within half a unit of
// the last decimal when rounded; the report equals planToJson's; thinning keeps every stage
// boundary and the stages index the kept samples.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "pickplace/formats/plan_json.hpp"
#include "pickplace/formats/task_file.hpp"
#include "pickplace/program/planner.hpp"
#include "studio/studio.hpp"

namespace pickplace {
namespace {

using nlohmann::json;

const Plan& defaultPlan() {
  static const Plan plan = *planTaskText("", "<default program>");
  return plan;
}

/// The planner's value of sample k for every column of the answer, in the answer's layout.
void expectSamplesAgree(const json& samples, const Plan& plan, const std::vector<std::size_t>& kept,
                        double tolerance) {
  ASSERT_EQ(samples["t"].size(), kept.size());
  ASSERT_EQ(samples["q"].size(), kept.size());
  ASSERT_EQ(samples["qd"].size(), kept.size());
  ASSERT_EQ(samples["qdd"].size(), kept.size());
  ASSERT_EQ(samples["tcp"].size(), kept.size());
  ASSERT_EQ(samples["gripper"].size(), kept.size());
  ASSERT_EQ(samples["stage"].size(), kept.size());
  double worst = 0;
  auto agree = [&](const json& value, double expected, const char* what, std::size_t row) {
    ASSERT_TRUE(value.is_number()) << what << " of sample " << row;
    const double error = std::abs(value.get<double>() - expected);
    worst = std::max(worst, error);
    if (tolerance == 0) {
      ASSERT_EQ(value.get<double>(), expected) << what << " of sample " << row;
    } else {
      ASSERT_LE(error, tolerance) << what << " of sample " << row;
    }
  };
  const PlanSamples on_demand(plan);
  for (std::size_t row = 0; row < kept.size(); ++row) {
    const std::size_t k = kept[row];
    const TrajectorySample& s = on_demand[k];
    agree(samples["t"][row], s.t, "t", row);
    for (std::size_t j = 0; j < std::size_t{kDof}; ++j) {
      const auto i = static_cast<Eigen::Index>(j);
      agree(samples["q"][row][j], s.q[i], "q", row);
      agree(samples["qd"][row][j], s.qd[i], "qd", row);
      agree(samples["qdd"][row][j], s.qdd[i], "qdd", row);
    }
    for (std::size_t c = 0; c < 3; ++c) {
      agree(samples["tcp"][row][c], s.X_WT.translation()[static_cast<Eigen::Index>(c)], "tcp", row);
    }
    agree(samples["gripper"][row], on_demand.gripper(k), "gripper", row);
    EXPECT_EQ(samples["stage"][row], on_demand.stage(k)) << "stage of sample " << row;
  }
  if (tolerance > 0) {
    EXPECT_GT(worst, 0.0) << "rounded samples that are all exact?";
  }
}

TEST(PlanJsonText, FullPrecisionSamplesAreThePlannersExactly) {
  const Plan& plan = defaultPlan();
  const json j = json::parse(planToJsonText(plan));
  std::vector<std::size_t> all(plan.sample_times.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  expectSamplesAgree(j["samples"], plan, all, 0.0);
  EXPECT_EQ(j["sample_count"], plan.sample_times.size());
  EXPECT_EQ(j["samples_total"], plan.sample_times.size());
  EXPECT_EQ(j["sample_stride"], 1);
  EXPECT_TRUE(j["sample_decimals"].is_null());
  // The rest is planToJson's report, unchanged.
  json report = j;
  for (const char* key : {"samples", "samples_total", "sample_stride", "sample_decimals"})
    report.erase(key);
  EXPECT_EQ(report, planToJson(plan, false));
  // planToJson with samples has the same samples (the CLI's plan --json --samples).
  EXPECT_EQ(j["samples"], planToJson(plan, true)["samples"]);
}

TEST(PlanJsonText, RoundedSamplesAgreeToTheirPrecision) {
  const Plan& plan = defaultPlan();
  for (int decimals : {6, 3, 9}) {
    PlanJsonOptions options;
    options.sample_decimals = decimals;
    const json j = json::parse(planToJsonText(plan, options));
    std::vector<std::size_t> all(plan.sample_times.size());
    for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
    // Half a unit of the last decimal, and the product's rounding (|x| < 100 here).
    const double tolerance = 0.5 * std::pow(10.0, -decimals) + 1e-13;
    SCOPED_TRACE(decimals);
    expectSamplesAgree(j["samples"], plan, all, tolerance);
    EXPECT_EQ(j["sample_decimals"], decimals);
    EXPECT_DOUBLE_EQ(j["cycle_time_s"].get<double>(), plan.report.cycle_time_s);
  }
}

TEST(PlanJsonText, ThinningKeepsEveryStageBoundary) {
  const Plan& plan = defaultPlan();
  PlanJsonOptions options;
  options.max_samples = 1000;
  options.sample_decimals = 6;
  const json j = json::parse(planToJsonText(plan, options));
  const std::vector<std::size_t> kept = thinnedSampleIndices(plan, 1000);
  ASSERT_GT(plan.sample_times.size(), 5000u);
  EXPECT_LE(kept.size(), 1000u + 2 * plan.stages.size());
  EXPECT_GE(kept.size(), 900u);
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), plan.sample_times.size() - 1);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  expectSamplesAgree(j["samples"], plan, kept, 0.5e-6 + 1e-13);
  EXPECT_EQ(j["sample_count"], kept.size());
  EXPECT_EQ(j["samples_total"], plan.sample_times.size());
  EXPECT_EQ(j["sample_stride"], (plan.sample_times.size() + 999) / 1000);
  ASSERT_EQ(j["stages"].size(), plan.stages.size());
  for (std::size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& stage = plan.stages[i];
    const json& out = j["stages"][i];
    ASSERT_TRUE(out["first_sample"].is_number_integer()) << out;
    EXPECT_EQ(kept[out["first_sample"].get<std::size_t>()],
              static_cast<std::size_t>(stage.first_sample));
    EXPECT_EQ(kept[out["last_sample"].get<std::size_t>()],
              static_cast<std::size_t>(stage.last_sample));
  }
  // No thinning when the plan is short enough.
  EXPECT_EQ(thinnedSampleIndices(plan, plan.sample_times.size()).size(), plan.sample_times.size());
  EXPECT_EQ(thinnedSampleIndices(plan, 0).size(), plan.sample_times.size());
}

TEST(PlanJsonText, NumbersAreValidJsonInEveryCorner) {
  const Plan& plan = defaultPlan();
  std::vector<TrajectorySample> rows(3);
  TrajectorySample& s = rows[0];
  s.q << -1e-9, 0.5, 2.0, -0.1234566, 1e20, std::numeric_limits<double>::quiet_NaN();
  s.qd << std::numeric_limits<double>::infinity(), -2.5, 1e-7, 9.9999996, -0.0, 123456.000001;
  const std::vector<double> gripper = {0.0, -0.0, 1.0};
  const std::vector<int> stage = {0, 0, 1};
  const std::string text = sampleColumnsJsonText(rows, gripper, stage, 6);
  ASSERT_TRUE(json::accept(text)) << text.substr(0, 400);
  const json q = json::parse(text)["q"][0];
  const json qd = json::parse(text)["qd"][0];
  EXPECT_EQ(q.dump(), "[0,0.5,2,-0.123457,1e+20,null]");  // nlohmann prints 1e20 as 1e+20
  EXPECT_EQ(qd.dump(), "[null,-2.5,0,10,0,123456.000001]");
  // The text itself: no "-0", no trailing zeros.
  EXPECT_NE(text.find("[0,0.5,2,-0.123457,1e+20,null]"), std::string::npos);
  EXPECT_EQ(text.find("-0,"), std::string::npos);
  EXPECT_EQ(text.find("-0]"), std::string::npos);
  // Full precision: the shortest text that reads back as the same double.
  const json full = json::parse(sampleColumnsJsonText(rows, gripper, stage, -1))["q"][0];
  EXPECT_EQ(full[0].get<double>(), -1e-9);
  EXPECT_EQ(full[3].get<double>(), -0.1234566);
  EXPECT_TRUE(full[5].is_null());
  // planToJsonText writes its samples with the same writer.
  const json j = json::parse(planToJsonText(plan, {.max_samples = 3, .sample_decimals = 6}));
  const std::vector<std::size_t> kept = thinnedSampleIndices(plan, 3);
  const PlanSamples samples(plan);
  std::vector<double> kept_gripper;
  std::vector<int> kept_stage;
  for (const std::size_t k : kept) {
    kept_gripper.push_back(samples.gripper(k));
    kept_stage.push_back(samples.stage(k));
  }
  EXPECT_EQ(j["samples"],
            json::parse(sampleColumnsJsonText(samples.gather(kept), kept_gripper, kept_stage, 6)));
  // Without samples: the report only.
  PlanJsonOptions no_samples;
  no_samples.with_samples = false;
  EXPECT_FALSE(json::parse(planToJsonText(plan, no_samples)).contains("samples"));
}

}  // namespace
}  // namespace pickplace
