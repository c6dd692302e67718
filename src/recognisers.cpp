// puppetry::compiled — the default recognisers and searches instantiated once (explicit
// instantiation definitions). TUs that link the library see the matching `extern template`
// declarations (<puppetry/detail/compiled.hpp>, switched on by PUPPETRY_COMPILED).
#define PUPPETRY_COMPILED_INSTANTIATING 1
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
