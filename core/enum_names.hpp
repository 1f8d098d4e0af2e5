#pragma once
// The names of the configuration enums as they appear in scene files, JSON and reports: one table
// per enum, in documentation order. The scene schema (app/scene_schema.hpp) reads and writes
// them; report writers call name_of(). Adding a value: extend the enum and its table here.
#include <optional>
#include <span>
#include <string_view>

#include "core/actuator.hpp"
#include "core/collision.hpp"
#include "core/controller.hpp"
#include "core/dynamics_params.hpp"
#include "core/ik_solver.hpp"
#include "core/measured.hpp"
#include "core/model.hpp"
#include "core/trajectory.hpp"

namespace softik::core {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

inline constexpr EnumName<Convention> kConventionNames[] = {{Convention::Pcc, "pcc"},
                                                            {Convention::Paper, "paper"}};
inline constexpr EnumName<IkSolverKind> kIkSolverNames[] = {
    {IkSolverKind::Sqp, "sqp"}, {IkSolverKind::Dls, "dls"}, {IkSolverKind::Analytic, "analytic"}};
inline constexpr EnumName<GlobalSearch> kGlobalSearchNames[] = {
    {GlobalSearch::Auto, "auto"}, {GlobalSearch::Always, "always"}, {GlobalSearch::Off, "off"}};
inline constexpr EnumName<SecondaryTask> kSecondaryTaskNames[] = {
    {SecondaryTask::None, "none"},
    {SecondaryTask::TipAngle, "tip_angle"},
    {SecondaryTask::TipDirection, "tip_direction"},
    {SecondaryTask::MinPressure, "min_pressure"}};
inline constexpr EnumName<IkReason> kIkReasonNames[] = {
    {IkReason::Converged, "converged"},
    {IkReason::OutsideWorkspace, "outside_workspace"},
    {IkReason::Blocked, "blocked"},
    {IkReason::IterationLimit, "iteration_limit"}};
inline constexpr EnumName<ObstacleKind> kObstacleKindNames[] = {{ObstacleKind::Sphere, "sphere"},
                                                                {ObstacleKind::Capsule, "capsule"},
                                                                {ObstacleKind::Box, "box"},
                                                                {ObstacleKind::Plane, "plane"}};
inline constexpr EnumName<TrajectoryKind> kTrajectoryKindNames[] = {
    {TrajectoryKind::Flower, "flower"},         {TrajectoryKind::Circle, "circle"},
    {TrajectoryKind::Helix, "helix"},           {TrajectoryKind::Line, "line"},
    {TrajectoryKind::Expression, "expression"}, {TrajectoryKind::Waypoints, "waypoints"}};
inline constexpr EnumName<FlowerStyle> kFlowerStyleNames[] = {{FlowerStyle::Rose, "rose"},
                                                              {FlowerStyle::Authors, "authors"}};
inline constexpr EnumName<ControllerMode> kControllerModeNames[] = {
    {ControllerMode::Model, "model"},
    {ControllerMode::Pd, "pd"},
    {ControllerMode::Replay, "replay"},
    {ControllerMode::Pressures, "pressures"}};
inline constexpr EnumName<Feedforward> kFeedforwardNames[] = {{Feedforward::Static, "static"},
                                                              {Feedforward::Full, "full"}};
inline constexpr EnumName<ActuationKind> kActuationKindNames[] = {
    {ActuationKind::Bellows, "bellows"}, {ActuationKind::Direct, "direct"}};
inline constexpr EnumName<MassConvention> kMassConventionNames[] = {
    {MassConvention::Code, "code"}, {MassConvention::Conserving, "conserving"}};
inline constexpr EnumName<MeasuredQuantity> kMeasuredQuantityNames[] = {
    {MeasuredQuantity::Curvature, "curvature"}, {MeasuredQuantity::BendingAngle, "bending_angle"}};

// The table of an enum, found by overload on the enum type: enum_names(IkSolverKind{}).
inline std::span<const EnumName<Convention>> enum_names(Convention) { return kConventionNames; }
inline std::span<const EnumName<IkSolverKind>> enum_names(IkSolverKind) { return kIkSolverNames; }
inline std::span<const EnumName<GlobalSearch>> enum_names(GlobalSearch) {
  return kGlobalSearchNames;
}
inline std::span<const EnumName<SecondaryTask>> enum_names(SecondaryTask) {
  return kSecondaryTaskNames;
}
inline std::span<const EnumName<IkReason>> enum_names(IkReason) { return kIkReasonNames; }
inline std::span<const EnumName<ObstacleKind>> enum_names(ObstacleKind) {
  return kObstacleKindNames;
}
inline std::span<const EnumName<TrajectoryKind>> enum_names(TrajectoryKind) {
  return kTrajectoryKindNames;
}
inline std::span<const EnumName<FlowerStyle>> enum_names(FlowerStyle) { return kFlowerStyleNames; }
inline std::span<const EnumName<ControllerMode>> enum_names(ControllerMode) {
  return kControllerModeNames;
}
inline std::span<const EnumName<Feedforward>> enum_names(Feedforward) { return kFeedforwardNames; }
inline std::span<const EnumName<ActuationKind>> enum_names(ActuationKind) {
  return kActuationKindNames;
}
inline std::span<const EnumName<MassConvention>> enum_names(MassConvention) {
  return kMassConventionNames;
}
inline std::span<const EnumName<MeasuredQuantity>> enum_names(MeasuredQuantity) {
  return kMeasuredQuantityNames;
}

// The name of a value ("?" for a value missing from its table, which a test rules out).
template <class E>
const char* name_of(E value) {
  for (const EnumName<E>& n : enum_names(E{}))
    if (n.value == value) return n.name;
  return "?";
}

// The value of a name; nullopt when the name is unknown.
template <class E>
std::optional<E> value_of(std::string_view name) {
  for (const EnumName<E>& n : enum_names(E{}))
    if (name == n.name) return n.value;
  return std::nullopt;
}

}  // namespace softik::core
