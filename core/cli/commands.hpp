#pragma once
#include <string>
#include <vector>

namespace ocelot::cli {

int cmdPlugins(const std::vector<std::string>& args);
int cmdValidate(const std::vector<std::string>& args);
int cmdRun(const std::vector<std::string>& args);
int cmdCheck(const std::vector<std::string>& args);
int cmdPlot(const std::vector<std::string>& args);  // plot.cpp
int cmdView(const std::vector<std::string>& args);  // view.cpp

}  // namespace ocelot::cli
