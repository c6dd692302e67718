// puppetry::compiled: the default types instantiated once (explicit instantiation definitions).
// Programs that link this library see the matching `extern template` declarations
// (<puppetry/detail/compiled.hpp>, switched on by PUPPETRY_COMPILED) and do not instantiate
// them again. Other src/*.cpp files (the facade) join the same library (CMakeLists.txt globs src/).
#define PUPPETRY_COMPILED_INSTANTIATING 1
#include <puppetry/puppetry.hpp>

namespace puppetry {
template class Recogniser<BruteForceSearch>;
template class Controller<ScriptedRecogniser>;
template class Controller<Recogniser<BruteForceSearch>>;
template class ExhaustiveSearch<float>;
template class MaskSearch<float>;
template class PaperRecogniser<float>;
template class BruteForceKnn<float>;
}  // namespace puppetry
