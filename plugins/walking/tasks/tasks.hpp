#pragma once
// Registration of the walking tasks, one function per source file.
#include "ocelot/plugin.hpp"

namespace ocelot::walking::tasks {

void registerLinearTasks(PluginRegistrar& r);    // linear_tasks.cpp
void registerRotationTasks(PluginRegistrar& r);  // rotation_tasks.cpp
void registerMotionTasks(PluginRegistrar& r);    // motion_tasks.cpp

}  // namespace ocelot::walking::tasks
