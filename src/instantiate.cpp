// puppetry::compiled: the default types instantiated once (explicit instantiation definitions).
// Programs that link this library see the matching `extern template` declarations
// (<puppetry/detail/compiled.hpp>, switched on by PUPPETRY_COMPILED) and do not instantiate
// them again. The Character facade (character.hpp) is defined here too: including the umbrella
// header with PUPPETRY_COMPILED_INSTANTIATING compiles its definitions (detail/character_impl.hpp)
// and the saved-model reader/writer once, as ordinary functions (detail/header_only.hpp); its
// Controller<PuppetRecogniser> and Controller<PaperPuppetRecogniser> are instantiated by them.
// Other src/*.cpp files join the same library (CMakeLists.txt globs src/).
#define PUPPETRY_COMPILED_INSTANTIATING 1
#include <puppetry/puppetry.hpp>

namespace puppetry {
template class Recogniser<BruteForceSearch>;
template class ExhaustiveSearch<float>;
template class MaskSearch<float>;
template class PaperRecogniser<float>;
template class BruteForceKnn<float>;
}  // namespace puppetry
