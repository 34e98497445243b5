// The one unit grammar: words, dimensions, conversions to code units, declared units.
#include <catch2/catch.hpp>

#include <string>

#include "cloudfall/params.hpp"
#include "cloudfall/unit_grammar.hpp"
#include "cloudfall/units.hpp"
#include "cloudfall_core/config.hpp"
#include "cloudfall_core/snapshot.hpp"

using namespace cloudfall;
using Catch::Matchers::Contains;

namespace {
double quantity(const std::string& text, const std::string& unit) {
  double v = 0;
  std::string err;
  if (!core::parse_quantity(text, unit, &v, &err)) FAIL(text << " in " << unit << ": " << err);
  return v;
}
std::string quantity_error(const std::string& text, const std::string& unit) {
  double v = 0;
  std::string err;
  CHECK_FALSE(core::parse_quantity(text, unit, &v, &err));
  return err;
}
}  // namespace

TEST_CASE("unit grammar: power and the cooling and heating dimensions", "[units]") {
  CHECK(dimension_name(parse_unit("erg/s").dimension) == "power");
  CHECK(dimension_name(parse_unit("W").dimension) == "power");
  CHECK(dimension_name(parse_unit("Lsun").dimension) == "power");
  CHECK(dimension_name(parse_unit("erg/s/g").dimension) == "specific power");
  CHECK(dimension_name(parse_unit("erg/cm^3/s").dimension) == "volume emissivity");
  CHECK(dimension_name(parse_unit("erg cm^3/s").dimension) == "cooling coefficient");
  CHECK(dimension_name(parse_unit("erg/g/K").dimension) == "specific heat");
  CHECK(quantity("1 Lsun", "erg/s") == Approx(3.828e33));
  CHECK(quantity("2 W", "erg/s") == Approx(2e7));
  CHECK(quantity("1e-26 erg/s", "erg/s") == Approx(1e-26));
  CHECK(quantity("1 J/s/kg", "erg/s/g") == Approx(1e4));
  CHECK(quantity("1e-3 erg/m^3/s", "erg/cm^3/s") == Approx(1e-9));
}

TEST_CASE("unit grammar: the run file's spellings still convert", "[units]") {
  CHECK(quantity("1 g/cm3", "g/cm^3") == 1.0);
  CHECK(quantity("1 1/cm^3", "cm^-3") == 1.0);
  CHECK(quantity("2.2 km/s", "cm/s") == Approx(2.2e5));
  CHECK(quantity("1 kpc", "pc") == Approx(1e3));
  CHECK(quantity("1 Myr", "yr") == Approx(1e6));
  CHECK(quantity("1e4 Msun", "Msun") == 1e4);
  CHECK(quantity("5", "K") == 5.0);  // a bare number is in the declared unit
  CHECK(std::isinf(quantity(".inf K", "K")));
}

TEST_CASE("unit grammar: mistakes name the word, the dimension and the spellings", "[units]") {
  CHECK_THAT(quantity_error("1 erg/sec", "erg/s"), Contains("unknown unit 'erg/sec' (accepted for a power: erg/s, W, Lsun)"));
  CHECK_THAT(quantity_error("1 km/s", "erg/s"), Contains("'1 km/s' is a velocity, expected a power"));
  CHECK_THAT(quantity_error("1 K", "erg cm^3/s"), Contains("is a temperature, expected a cooling coefficient"));
  CHECK_THAT(quantity_error("nan", "K"), Contains("expected a number"));
  CHECK_THROWS_WITH(parse_unit("code_length"), Contains("is a code unit"));
  CHECK_THROWS_WITH(parse_unit("erg/"), Contains("a '/' needs a unit on each side"));
}

TEST_CASE("UnitSystem::to_code converts any unit expression to code units", "[units]") {
  const UnitSystem u = UnitSystem::from_mass_length(1e4 * constants::M_sun, 12.6 * constants::parsec);
  CHECK(u.to_code(12.6, "pc") == Approx(1.0));
  CHECK(u.to_code(1e4, "Msun") == Approx(1.0));
  CHECK(u.to_code(u.velocity_cm_s / 1e5, "km/s") == Approx(1.0));
  CHECK(u.to_code(70, "K") == 70.0);  // temperatures stay in kelvin
  // A heating rate per particle mass: erg/s/g to code specific energy per code time.
  CHECK(u.to_code(1.0, "erg/s/g") == Approx(u.time_s / u.specific_energy_erg_g));
  CHECK(u.to_code(1.0, "Lsun") == Approx(constants::L_sun * u.time_s / u.energy_erg));
  CHECK(u.from_code(u.to_code(3.5e-26, "erg/s"), "erg/s") == Approx(3.5e-26));
  CHECK(u.to_code(2.0, "code_time") == Approx(2.0));
  CHECK_THROWS_WITH(u.to_code(1.0, "furlong"), Contains("unknown word 'furlong'"));
}

TEST_CASE("output and input share the words: a snapshot unit converts like a quantity", "[units]") {
  const UnitSystem u = UnitSystem::from_mass_length(constants::M_sun, constants::parsec);
  CHECK(core::unit_cgs_factor("erg/s", u) == 1.0);
  CHECK(core::unit_cgs_factor("Lsun", u) == Approx(3.828e33));
  CHECK(core::unit_cgs_factor("kpc", u) == Approx(1e3 * constants::parsec));  // once only in the run file's words
  CHECK(core::unit_cgs_factor("g/cm3", u) == 1.0);
}

TEST_CASE("ParamSpec refuses an unknown unit when the spec is built", "[units][params]") {
  ParamSpec s("heat", "test heating");
  CHECK_NOTHROW(s.optional<double>("Gamma", 1e-26, "heating rate").unit("erg/s"));
  CHECK_NOTHROW(s.optional<double>("Lambda", 1e-27, "cooling coefficient").unit("erg cm^3/s"));
  CHECK_NOTHROW(s.optional<double>("dt", 0.1, "step").unit("code"));
  CHECK_THROWS_WITH(s.optional<double>("rate", 1.0, "rate").unit("erg/sec"),
                    Contains("parameter 'heat.rate': unit 'erg/sec' is not a unit: unknown word 'sec'") &&
                        Contains("erg") && Contains("Lsun"));
  CHECK_THROWS_WITH(s.optional<double>("r", 1.0, "r").unit("code_length"), Contains("is a code unit"));
}

TEST_CASE("every unit word has a dimension name or a finite cgs value", "[units]") {
  for (const auto& w : unit_words()) {
    INFO(w.word);
    if (w.code) continue;
    CHECK(w.cgs > 0);
    CHECK(parse_unit(w.word).cgs == w.cgs);
  }
  CHECK_THAT(unit_word_list(), Contains("Lsun") && Contains("erg") && Contains("code_length"));
}
