#include "ocelot/component.hpp"

#include <cmath>

#include "ocelot/error.hpp"

namespace ocelot {

bool KnotSelection::contains(int knot, int num_knots) const {
  switch (which) {
    case Which::All:
      return true;
    case Which::Initial:
      return knot == 0;
    case Which::Final:
      return knot == num_knots - 1;
    case Which::Interior:
      return knot > 0 && knot < num_knots - 1;
    case Which::AllButInitial:
      return knot > 0;
    case Which::List:
      for (int k : list)
        if ((k >= 0 ? k : num_knots + k) == knot) return true;
      return false;
  }
  return false;
}

KnotSelection KnotSelection::parse(const std::string& text) {
  KnotSelection s;
  if (text == "all")
    s.which = Which::All;
  else if (text == "initial")
    s.which = Which::Initial;
  else if (text == "final")
    s.which = Which::Final;
  else if (text == "interior")
    s.which = Which::Interior;
  else if (text == "all_but_initial")
    s.which = Which::AllButInitial;
  else
    throw ConfigError("knot selection '" + text +
                      "' is not one of: all, initial, final, interior, all_but_initial");
  return s;
}

double WeightSchedule::at(double t_rel) const {
  if (growth == 0.0) return weight;
  return weight * std::pow(1.0 + growth * t_rel, power);
}

std::vector<double> ProblemComponent::runtimeParameter(const std::string& name) const {
  throw ConfigError("this plugin has no runtime parameter '" + name + "'");
}

void ProblemComponent::setRuntimeParameter(const std::string& name, const std::vector<double>&) {
  throw ConfigError("this plugin has no runtime parameter '" + name + "'");
}

void ResourceRegistry::add(const std::string& name, std::shared_ptr<Resource> resource) {
  if (resources_.count(name)) throw ConfigError("resource '" + name + "' is defined twice");
  resources_[name] = std::move(resource);
}

bool ResourceRegistry::has(const std::string& name) const {
  return resources_.count(name) > 0;
}

std::vector<std::string> ResourceRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [k, v] : resources_) out.push_back(k);
  return out;
}

std::shared_ptr<Resource> ResourceRegistry::getRaw(const std::string& name,
                                                   const std::string& requester) const {
  auto it = resources_.find(name);
  if (it == resources_.end()) {
    std::string list;
    for (const auto& [k, v] : resources_) list += (list.empty() ? "" : ", ") + k;
    throw ConfigError(
        "plugin '" + requester + "' needs resource '" + name +
        "', which the config does not define (defined: " + (list.empty() ? "none" : list) + ")");
  }
  return it->second;
}

void ResourceRegistry::failType(const std::string& name, const std::string& requester) const {
  throw ConfigError("plugin '" + requester + "': resource '" + name +
                    "' is not of the kind this plugin needs");
}

}  // namespace ocelot
