// puppetry::compiled — save_puppet_model / load_puppet_model
// (detail/header_only.hpp: this TU defines block PUPPET_MODEL_IO; every other block is only declared here).
#define PUPPETRY_COMPILED_INSTANTIATING 1
#define PUPPETRY_INSTANTIATE_PUPPET_MODEL_IO 1
#include <puppetry/io/puppet_model_io.hpp>
