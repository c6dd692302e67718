// puppetry::compiled (the runtime unit) — ControllerCore, the recogniser-independent part of every
// Controller<R>, and the model file's reader and writer (save_puppet_model / load_puppet_model:
// an engine loads a saved model at start-up).
// detail/header_only.hpp: this TU defines blocks CONTROLLER and PUPPET_MODEL_IO; every other
// block is only declared here.
#define PUPPETRY_COMPILED_INSTANTIATING 1
#define PUPPETRY_INSTANTIATE_CONTROLLER 1
#define PUPPETRY_INSTANTIATE_PUPPET_MODEL_IO 1
#include <puppetry/control/controller.hpp>
#include <puppetry/io/puppet_model_io.hpp>
