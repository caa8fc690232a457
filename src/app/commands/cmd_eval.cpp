// rbpf-slam eval --relations F TRAJECTORY: the Kümmerle et al. (2009) metric.
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands/commands.h"
#include "io/eval/evaluator.h"
#include "io/file_output.h"

namespace rbpf {
namespace {

struct EvalArgs {
  std::string relations, trajectory, json_out;
  double max_time_offset_s = 0.5;
};

nlohmann::json stat_json(const ErrorStat& s) { return {{"mean", s.mean}, {"std", s.stddev}}; }

void run_eval(const EvalArgs& a) {
  if (!std::isfinite(a.max_time_offset_s) || a.max_time_offset_s < 0) {
    char got[32];
    std::snprintf(got, sizeof got, "%g", a.max_time_offset_s);
    throw std::runtime_error(std::string("--max-time-offset must be a number of seconds >= 0, got ") + got);
  }
  EvaluationOptions opt;
  opt.max_time_offset_s = a.max_time_offset_s;
  const std::vector<Relation> relations = read_relations(a.relations);
  if (relations.empty()) throw std::runtime_error(a.relations + ": the relations file holds no relations");
  const std::vector<TimedPose> trajectory = read_trajectory(a.trajectory);
  if (trajectory.empty()) throw std::runtime_error(a.trajectory + ": the trajectory holds no poses");
  const EvaluationResult r = evaluate_relations(trajectory, relations, opt);
  // Zeroed figures would read as a perfect score: fail before printing them.
  if (r.matched == 0) throw std::runtime_error("no relation matched the trajectory's timestamps");
  std::printf("relations: %zu, matched: %zu\n", r.relations, r.matched);
  std::printf("translational error: %.4f +- %.4f m   (squared %.5f +- %.5f m^2)\n", r.trans_m.mean,
              r.trans_m.stddev, r.trans_sq_m2.mean, r.trans_sq_m2.stddev);
  std::printf("rotational error:    %.3f +- %.3f deg (squared %.6f +- %.6f rad^2)\n",
              r.rot_deg.mean, r.rot_deg.stddev, r.rot_sq_rad2.mean, r.rot_sq_rad2.stddev);
  if (!a.json_out.empty()) {
    const nlohmann::json j = {{"relations", r.relations},       {"matched", r.matched},
                              {"trans_m", stat_json(r.trans_m)}, {"trans_sq_m2", stat_json(r.trans_sq_m2)},
                              {"rot_rad", stat_json(r.rot_rad)}, {"rot_sq_rad2", stat_json(r.rot_sq_rad2)},
                              {"rot_deg", stat_json(r.rot_deg)}};
    // Numbers only for now; replace keeps dump() from throwing should a path
    // (any bytes, maybe not UTF-8) be added.
    const std::string text = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
    io_detail::write_whole_file(a.json_out, text + "\n");  // checks the close too
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* cmd = app.add_subcommand("eval", "score a trajectory against ground-truth relations");
  cmd->add_option("trajectory", args->trajectory, "trajectory file: timestamp x y theta per line")
      ->required();
  cmd->add_option("--relations", args->relations, "relations file (Kuemmerle et al. 2009)")
      ->required();
  cmd->add_option("--json", args->json_out, "also write the figures as JSON here");
  cmd->add_option("--max-time-offset", args->max_time_offset_s,
                  "a relation whose nearest pose is further away in time is not matched [s]");
  cmd->callback([args] { run_eval(*args); });
}

}  // namespace rbpf
