// puppetry::offline — the offline builder, build_puppet
// (detail/header_only.hpp: this TU defines block BUILD_PUPPET; every other block is only declared here).
#define PUPPETRY_COMPILED_INSTANTIATING 1
#define PUPPETRY_INSTANTIATE_BUILD_PUPPET 1
#include <puppetry/build/build_puppet.hpp>
