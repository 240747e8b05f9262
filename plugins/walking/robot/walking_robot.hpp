#pragma once
// Internal interface of the walking_robot plugin library (not installed).
#include <memory>
#include <string>
#include <vector>

#include "ocelot/plugin.hpp"
#include "ocelot/walking/resources.hpp"

namespace urdf {
class ModelInterface;
}

namespace ocelot::walking {

void registerUrdfRobot(PluginRegistrar& registrar);
void registerFloatingBase(PluginRegistrar& registrar);
void registerConstraints(PluginRegistrar& registrar);

// The robot resource (config key `robot`) for the plugin being built.
std::shared_ptr<const RobotResource> robotResource(const BuildContext& ctx);

// CoM height above the lowest contact point in the standing configuration [m].
double standingComHeight(const RobotResource& robot);

// The parsed URDF at `path`, read with readInputFile (regular files up to a size
// limit). Throws Error naming the file when it cannot be read or parsed.
std::shared_ptr<urdf::ModelInterface> readUrdf(const std::string& path);

// Per joint of `joints`: whether the URDF makes it prismatic (its values are then
// metres, not angles). Throws ConfigError naming the file if it cannot be read.
std::vector<bool> prismaticJoints(const std::string& urdf_path,
                                  const std::vector<std::string>& joints);

// Parameter helpers; errors are ConfigErrors about `key` (Params::fail), `what`
// says which entry.
std::string formatNumber(double v);
double finiteNumber(const Params& p, const std::string& key, const YAML::Node& n,
                    const std::string& what);
void checkMapKeys(const Params& p, const std::string& key, const YAML::Node& n,
                  const std::vector<std::string>& valid, const std::string& what);
// Index of a controlled joint in s, or a ConfigError with the closest name.
int controlledJoint(const Params& p, const std::string& key, const robot::Model& model,
                    const std::string& name);

// A complete, small problem (3 intervals, trapezoidal, multiple shooting, ipopt)
// with the robot section `robot` (YAML text starting with "robot:"), the
// floating_base dynamics and `section` (YAML text, e.g. "constraints: [...]").
// Variables owned by other walking plugins are declared in the config with
// single_integrator dynamics (control <name>_rate): `standins` lists them (kCom,
// kMomentum, contact point positions).
std::string problemConfig(const std::string& robot, const std::string& section,
                          const std::vector<std::string>& standins);
// The example problems of the plugins: problemConfig on lynxRobotConfig().
std::string exampleConfig(const std::string& section, const std::vector<std::string>& standins);
// lynx in its walking posture (robots/lynx/README.md), 23 joints, 4 corners per sole.
const char* lynxRobotConfig();
// pointPosition(left, 0..per_foot-1), then the right foot's.
std::vector<std::string> pointPositionNames(int per_foot);

}  // namespace ocelot::walking
