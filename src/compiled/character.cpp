// puppetry::compiled (the runtime unit) — the Character facade with its Controller<PuppetRecogniser>
// and Controller<PaperPuppetRecogniser>, and the default recognisers and searches instantiated
// once (explicit instantiation definitions; TUs that link the library see the matching
// `extern template` declarations, <puppetry/detail/compiled.hpp>).
// detail/header_only.hpp: this TU defines block CHARACTER; every other block is only declared here.
// One TU for both: they instantiate the same recogniser templates (docs/building.md).
#define PUPPETRY_COMPILED_INSTANTIATING 1
#define PUPPETRY_INSTANTIATE_CHARACTER 1
#include <puppetry/character.hpp>
#include <puppetry/recognition/knn_search.hpp>
#include <puppetry/recognition/paper/exhaustive_search.hpp>
#include <puppetry/recognition/paper/mask_search.hpp>
#include <puppetry/recognition/paper/paper_recogniser.hpp>
#include <puppetry/recognition/recogniser.hpp>

namespace puppetry {
template class Recogniser<BruteForceSearch>;
template class ExhaustiveSearch<float>;
template class MaskSearch<float>;
template class PaperRecogniser<float>;
template class BruteForceKnn<float>;
}  // namespace puppetry
