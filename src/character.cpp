// puppetry::compiled — the Character facade: its Controller<PuppetRecogniser> and Controller<PaperPuppetRecogniser>
// (detail/header_only.hpp: this TU defines block CHARACTER; every other block is only declared here).
#define PUPPETRY_COMPILED_INSTANTIATING 1
#define PUPPETRY_INSTANTIATE_CHARACTER 1
#include <puppetry/character.hpp>
