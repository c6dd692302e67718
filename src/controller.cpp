// puppetry::compiled — ControllerCore, the recogniser-independent part of every Controller<R>
// (detail/header_only.hpp: this TU defines block CONTROLLER; every other block is only declared here).
#define PUPPETRY_COMPILED_INSTANTIATING 1
#define PUPPETRY_INSTANTIATE_CONTROLLER 1
#include <puppetry/control/controller.hpp>
