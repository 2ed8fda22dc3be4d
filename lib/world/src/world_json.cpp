#include "gaitgen/world/world_json.hpp"

namespace gaitgen::world {

using io::Number;

Json WalkMeasuresJson(const WalkMeasures& m) {
  Json duty = Json::array();
  for (double d : m.duty_factor) duty.push_back(Number(d));
  return Json{{"distance_m", Number(m.distance_m)},
              {"mean_speed_mps", Number(m.mean_speed_mps)},
              {"lateral_drift_m", Number(m.lateral_drift_m)},
              {"heading_change_rad", Number(m.heading_change_rad)},
              {"fell", m.fell},
              {"fall_time_s", Number(m.fall_time_s)},
              {"max_roll_rad", Number(m.max_roll_rad)},
              {"max_pitch_rad", Number(m.max_pitch_rad)},
              {"body_height_m", Number(m.body_height_m)},
              {"duty_factor", duty},
              {"icr_violations",
               {{"contralateral", m.icr_violations.contralateral},
                {"ipsilateral", m.icr_violations.ipsilateral},
                {"order", m.icr_violations.order},
                {"total", m.icr_violations.Total()}}},
              {"cycles_counted", m.cycles_counted},
              {"triggers", m.triggers},
              {"energy_J", Number(m.energy_J)},
              {"cost_of_transport", Number(m.cost_of_transport)},
              {"transient_s", Number(m.transient_s)},
              {"sim_time_s", Number(m.sim_time_s)},
              {"wall_time_s", Number(m.wall_time_s)},
              {"learn_time_s", Number(m.learn_time_s)},
              {"learn_wall_time_s", Number(m.learn_wall_time_s)},
              {"diverged", m.diverged},
              {"stability_margin_min_m", Number(m.stability_margin_min_m)},
              {"stability_margin_mean_m", Number(m.stability_margin_mean_m)},
              {"stability_positive_fraction", Number(m.stability_positive_fraction)},
              {"load_mask", m.load_mask},
              {"legs_dropped", m.legs_dropped},
              {"false_drops", m.false_drops}};
}

Json WorldConfigJson(const WalkConfig& c) {
  const WorldParams& w = c.world;
  Json parameters = Json::object();
  for (const auto& [name, value] : c.parameters) parameters[name] = Number(value);
  return Json{{"cpg", std::string(CpgName(c.cpg))},
              {"gait", std::string(GaitName(c.gait))},
              {"seed", c.seed},
              {"duration_s", Number(c.duration_s)},
              {"mode", std::string(WalkModeName(c.mode))},
              {"adapt", std::string(LegAdaptName(c.adapt))},
              {"learn_iterations", c.learn_iterations},
              {"controller_dt", Number(c.controller_dt)},
              {"cpg_time_per_second", Number(c.cpg_time_per_second)},
              {"urdf", c.urdf.string()},
              {"parameters", parameters},
              {"world",
               {{"physics_step_s", Number(w.physics_step_s)},
                {"solver_iterations", w.solver_iterations},
                {"merge_fixed_links", w.merge_fixed_links},
                {"warm_start_servos", w.warm_start_servos},
                {"solver_residual_threshold", Number(w.solver_residual_threshold)},
                {"one_sided_servo_rows", w.one_sided_servo_rows},
                {"joint_space_servo_response", w.joint_space_servo_response},
                {"joint_space_contact_response", w.joint_space_contact_response},
                {"compact_solver_rows", w.compact_solver_rows},
                {"warm_start_factor", Number(w.warm_start_factor)},
                {"contact_erp", Number(w.contact_erp)},
                {"contact_cfm", Number(w.contact_cfm)},
                {"gyroscopic_term", w.gyroscopic_term},
                {"gravity_mps2", Number(w.gravity_mps2)},
                {"ground_friction", Number(w.ground_friction)},
                {"servo_stall_torque_Nm", Number(w.servo_stall_torque_Nm)},
                {"servo_max_speed_radps", Number(w.servo_max_speed_radps)},
                {"servo_time_constant_s", Number(w.servo_time_constant_s)},
                {"standing_height_m", Number(w.standing_height_m)},
                {"foot_reach_m", Number(w.foot_reach_m)},
                {"stride_m", Number(w.step.stride_m)},
                {"step_height_m", Number(w.step.step_height_m)},
                {"air_fraction", Number(w.step.air_fraction)},
                {"press_m", Number(w.step.press_m)},
                {"overreach", Number(w.step.overreach)},
                {"fall_tilt_rad", Number(w.fall_tilt_rad)},
                {"settle_s", Number(w.settle_s)},
                {"min_period_s", Number(w.min_period_s)},
                {"max_period_s", Number(w.max_period_s)},
                {"contact_debounce_s", Number(w.monitor.debounce_s)},
                {"overlap_tolerance_s", Number(w.monitor.overlap_tolerance_s)},
                {"transient_s", Number(w.monitor.transient_s)},
                {"loss",
                 {{"lost_error_rad", Number(w.loss.lost_error_rad)},
                  {"lost_after_s", Number(w.loss.lost_after_s)},
                  {"recovered_error_rad", Number(w.loss.recovered_error_rad)},
                  {"recovered_after_s", Number(w.loss.recovered_after_s)},
                  {"neighbour_shift", Number(w.loss.neighbour_shift)},
                  {"body_shift_m", Number(w.loss.body_shift_m)},
                  {"lift_height_m", Number(w.loss.lift_height_m)}}}}}};
}

Json WalkResultJson(const WalkConfig& c, const WalkResult& r) {
  Json j = WalkMeasuresJson(r.measures);
  j["config"] = WorldConfigJson(c);
  j["controller_config"] = io::ConfigJson(c.controller, c.cpg);
  j["learning_at_start"] = io::MetricsJson(r.learning);
  j["learned_at_end"] = io::LearnedJson(r.controller);
  return j;
}

}  // namespace gaitgen::world
