// puppetry::offline — train_recogniser, the default recogniser's offline training
// (detail/header_only.hpp: this TU defines block TRAIN_RECOGNISER; every other block is only declared here).
#define PUPPETRY_COMPILED_INSTANTIATING 1
#define PUPPETRY_INSTANTIATE_TRAIN_RECOGNISER 1
#include <puppetry/recognition/recogniser.hpp>
