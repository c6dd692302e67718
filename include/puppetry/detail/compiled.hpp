// The types puppetry::compiled (src/compiled/character.cpp) instantiates once, declared `extern
// template` for translation units that link it (CMake defines PUPPETRY_COMPILED for them), so a
// program does not instantiate the default recogniser and searches again (a program that drives
// a character uses the Character facade, character.hpp, whose Controllers are compiled there).
// The list is stated once here; each heavy header includes this file at its end with its own
// PUPPETRY_EXTERN_* switch (docs/building.md "The compiled unit").
// No include guard on purpose: each including header expands only its own block.
#if defined(PUPPETRY_COMPILED) && !defined(PUPPETRY_COMPILED_INSTANTIATING)

#if defined(PUPPETRY_EXTERN_RECOGNISER) && !defined(PUPPETRY_EXTERN_RECOGNISER_DONE)
#define PUPPETRY_EXTERN_RECOGNISER_DONE
namespace puppetry {
extern template class Recogniser<BruteForceSearch>;
}  // namespace puppetry
#endif

#if defined(PUPPETRY_EXTERN_EXHAUSTIVE_SEARCH) && !defined(PUPPETRY_EXTERN_EXHAUSTIVE_SEARCH_DONE)
#define PUPPETRY_EXTERN_EXHAUSTIVE_SEARCH_DONE
namespace puppetry {
extern template class ExhaustiveSearch<float>;
}  // namespace puppetry
#endif

#if defined(PUPPETRY_EXTERN_MASK_SEARCH) && !defined(PUPPETRY_EXTERN_MASK_SEARCH_DONE)
#define PUPPETRY_EXTERN_MASK_SEARCH_DONE
namespace puppetry {
extern template class MaskSearch<float>;
}  // namespace puppetry
#endif

#if defined(PUPPETRY_EXTERN_PAPER_RECOGNISER) && !defined(PUPPETRY_EXTERN_PAPER_RECOGNISER_DONE)
#define PUPPETRY_EXTERN_PAPER_RECOGNISER_DONE
namespace puppetry {
extern template class PaperRecogniser<float>;
}  // namespace puppetry
#endif

#if defined(PUPPETRY_EXTERN_KNN) && !defined(PUPPETRY_EXTERN_KNN_DONE)
#define PUPPETRY_EXTERN_KNN_DONE
namespace puppetry {
extern template class BruteForceKnn<float>;
}  // namespace puppetry
#endif

#endif  // PUPPETRY_COMPILED
