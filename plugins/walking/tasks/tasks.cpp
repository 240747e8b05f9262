// The walking tasks of Dafarra et al. (paper Sec. III) and of the reference
// settings, each a cost plugin with one scalar Lagrange term.
#include "tasks.hpp"

OCELOT_PLUGIN(registrar) {
  ocelot::walking::tasks::registerLinearTasks(registrar);
  ocelot::walking::tasks::registerRotationTasks(registrar);
  ocelot::walking::tasks::registerMotionTasks(registrar);
}
