// Scene files: bad input is an InputError naming the source, line, key and
// value; overrides apply; built-in scenes are valid.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <sstream>

#include "core/scene/scene.hpp"
#include "core/waves/waves.hpp"

using namespace reefsph;

namespace {

const char* kMinimal = R"toml([time]
end = 0.1
[particles]
dp = 0.01
[[water]]
polygon = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]]
)toml";

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    Config c = Config::from_string(text, "my.toml");
    for (const auto& s : sets) c.set(s);
    read_scene(c);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Config, MinimalSceneTakesDefaults) {
  Config c = Config::from_string(kMinimal, "my.toml");
  const Scene s = read_scene(c);
  EXPECT_EQ(s.scheme.name, SchemeKind::improved);
  EXPECT_EQ(s.scheme.shepard_interval, 20);
  EXPECT_DOUBLE_EQ(s.h(), 0.0125);
  EXPECT_DOUBLE_EQ(s.fluid.c0, 50.0);
  // Eq. (11): dt = 0.1 min(h/c0, sqrt(h/g)) = 0.1 * 0.0125/50.
  EXPECT_DOUBLE_EQ(s.dt(), 0.1 * 0.0125 / 50.0);
  EXPECT_DOUBLE_EQ(s.water[0].surface, 0.1);
}

TEST(Config, ConventionalDefaultsShepardOff) {
  Config c = Config::from_string(kMinimal, "my.toml");
  c.set("scheme.name=conventional");
  EXPECT_EQ(read_scene(c).scheme.shepard_interval, 0);
}

// "delta-plus" is the improved scheme with its own defaults; the paper's
// schemes keep theirs (no shifting, no diffusion).
TEST(Config, DeltaPlusDefaultsAndThePapersSchemesUntouched) {
  Config c = Config::from_string(kMinimal, "my.toml");
  c.set("scheme.name=delta-plus");
  const Scene s = read_scene(c);
  EXPECT_EQ(s.scheme.shepard_interval, 0);
  EXPECT_EQ(s.scheme.density_diffusion, DiffusionKind::antuono);
  EXPECT_EQ(s.scheme.shifting, ShiftingKind::lind);
  EXPECT_DOUBLE_EQ(s.scheme.shifting_coefficient, 2.0);
  // The kernel that carries a wave ten wavelengths within 1% per wavelength
  // (perf/waves.md), unless the scene sets one.
  EXPECT_DOUBLE_EQ(s.particles.h_over_dp, 2.5);
  // The sound speed from the scene (fluid.c0 = "auto") and twice eq. (11)'s
  // step, unless the scene gives them.
  EXPECT_TRUE(s.fluid.c0_auto);
  // With its particles weighed as their initial density (particles.mass),
  // 15 sqrt(g D): still water compressed by 0.44%.
  EXPECT_EQ(s.particles.mass, ParticleMass::initial_density);
  EXPECT_DOUBLE_EQ(s.fluid.c0, 15.0 * std::sqrt(9.81 * 0.1));
  EXPECT_DOUBLE_EQ(s.time.dt_factor, 0.2);
  Config given = Config::from_string(kMinimal, "my.toml");
  for (const char* set : {"scheme.name=delta-plus", "fluid.c0=12", "time.dt_factor=0.1"}) given.set(set);
  const Scene g = read_scene(given);
  EXPECT_FALSE(g.fluid.c0_auto);
  EXPECT_DOUBLE_EQ(g.fluid.c0, 12.0);
  EXPECT_DOUBLE_EQ(g.time.dt_factor, 0.1);
  for (const char* name : {"improved", "conventional"}) {
    Config p = Config::from_string(kMinimal, "my.toml");
    p.set(std::string("scheme.name=") + name);
    const Scene q = read_scene(p);
    EXPECT_EQ(q.scheme.density_diffusion, DiffusionKind::none) << name;
    EXPECT_EQ(q.scheme.shifting, ShiftingKind::none) << name;
    EXPECT_DOUBLE_EQ(q.particles.h_over_dp, 1.25) << name;  // the paper's
    EXPECT_FALSE(q.fluid.c0_auto) << name;
    EXPECT_DOUBLE_EQ(q.fluid.c0, 50.0) << name;
    EXPECT_DOUBLE_EQ(q.time.dt_factor, 0.1) << name;
  }
}

// Shifting and Antuono's diffusion ride on symplectic Euler's passes: asking
// for them with the leap-frog scheme is an input error naming the key.
TEST(Config, ShiftingNeedsASymplecticScheme) {
  std::string e = error_of(kMinimal, {"scheme.name=conventional", "scheme.shifting=lind"});
  EXPECT_NE(e.find("scheme.shifting"), std::string::npos) << e;
  EXPECT_NE(e.find("conventional"), std::string::npos) << e;
  e = error_of(kMinimal, {"scheme.name=conventional", "scheme.density_diffusion=antuono"});
  EXPECT_NE(e.find("scheme.density_diffusion"), std::string::npos) << e;
  EXPECT_EQ(error_of(kMinimal, {"scheme.name=conventional", "scheme.density_diffusion=molteni"}), "");
  e = error_of(kMinimal, {"scheme.name=conventional", "scheme.gradient_correction=all"});
  EXPECT_NE(e.find("scheme.gradient_correction"), std::string::npos) << e;
}

// scheme.integrator: the conventional scheme is the leap-frog's only; the
// leap-frog's one pass a step cannot read what another pass of the step
// computed, so the gradient correction needs symplectic Euler (Antuono's
// diffusion reads the step before's gradients).
TEST(Config, IntegratorChoices) {
  Config c = Config::from_string(kMinimal, "my.toml");
  c.set("scheme.name=delta-plus");
  c.set("scheme.integrator=leap-frog");
  const Scene s = read_scene(c);
  EXPECT_EQ(s.scheme.integrator, IntegratorKind::leap_frog);
  EXPECT_EQ(s.scheme.density_diffusion, DiffusionKind::antuono);
  EXPECT_EQ(s.scheme.shifting, ShiftingKind::lind);
  EXPECT_FALSE(s.scheme.records_pairs());
  // Delta-plus runs on the leap-frog unless it asks for the gradient
  // correction, which needs symplectic Euler; the improved scheme on the
  // paper's symplectic Euler.
  Config d = Config::from_string(kMinimal, "my.toml");
  d.set("scheme.name=delta-plus");
  EXPECT_EQ(read_scene(d).scheme.integrator, IntegratorKind::leap_frog);
  Config g = Config::from_string(kMinimal, "my.toml");
  g.set("scheme.name=delta-plus");
  g.set("scheme.gradient_correction=all");
  EXPECT_EQ(read_scene(g).scheme.integrator, IntegratorKind::symplectic_euler);
  Config i = Config::from_string(kMinimal, "my.toml");
  i.set("scheme.name=improved");
  EXPECT_EQ(read_scene(i).scheme.integrator, IntegratorKind::symplectic_euler);
  Config k = Config::from_string(kMinimal, "my.toml");
  k.set("scheme.name=conventional");
  EXPECT_EQ(read_scene(k).scheme.integrator, IntegratorKind::leap_frog);
  EXPECT_EQ(error_of(kMinimal, {"scheme.name=improved", "scheme.integrator=leap-frog"}), "");
  std::string e = error_of(kMinimal, {"scheme.name=conventional", "scheme.integrator=symplectic-euler"});
  EXPECT_NE(e.find("scheme.integrator"), std::string::npos) << e;
  EXPECT_NE(e.find("symplectic-euler"), std::string::npos) << e;
  EXPECT_EQ(
      error_of(kMinimal, {"scheme.name=improved", "scheme.integrator=leap-frog", "scheme.density_diffusion=antuono"}),
      "");
  e = error_of(kMinimal, {"scheme.name=delta-plus", "scheme.integrator=leap-frog", "scheme.gradient_correction=all"});
  EXPECT_NE(e.find("scheme.gradient_correction"), std::string::npos) << e;
  e = error_of(kMinimal, {"scheme.integrator=verlet"});
  EXPECT_NE(e.find("scheme.integrator"), std::string::npos) << e;
}

// scheme.pair_precision: single by default for delta-plus with the
// leap-frog, double for the paper's schemes and for delta-plus on
// symplectic Euler; single serves the leap-frog's one pass (symplectic
// Euler's passes record and replay their pairs in double), so with
// symplectic Euler it is refused, naming the key.
TEST(Config, SinglePrecisionPairsNeedTheLeapFrog) {
  auto precision = [](std::initializer_list<const char*> sets) {
    Config c = Config::from_string(kMinimal, "my.toml");
    for (const char* s : sets) c.set(s);
    return read_scene(c).scheme.pair_precision;
  };
  EXPECT_EQ(precision({"scheme.name=delta-plus"}), PairPrecision::single);
  EXPECT_EQ(precision({"scheme.name=delta-plus", "scheme.integrator=symplectic-euler"}), PairPrecision::double_);
  EXPECT_EQ(precision({"scheme.name=delta-plus", "scheme.pair_precision=double"}), PairPrecision::double_);
  EXPECT_EQ(precision({"scheme.name=improved"}), PairPrecision::double_);
  EXPECT_EQ(precision({"scheme.name=conventional"}), PairPrecision::double_);
  EXPECT_EQ(precision({"scheme.name=conventional", "scheme.pair_precision=single"}), PairPrecision::single);
  EXPECT_EQ(error_of(kMinimal, {"scheme.name=conventional", "scheme.pair_precision=single"}), "");
  std::string e = error_of(kMinimal, {"scheme.name=improved", "scheme.pair_precision=single"});
  EXPECT_NE(e.find("scheme.pair_precision"), std::string::npos) << e;
  EXPECT_NE(e.find("leap-frog"), std::string::npos) << e;
  e = error_of(kMinimal, {"scheme.pair_precision=half"});
  EXPECT_NE(e.find("scheme.pair_precision"), std::string::npos) << e;
}

// The near-surface correction needs its depth: without one it is an input
// error naming the depth key; with one (or for "all") the scene reads.
TEST(Config, SurfaceGradientCorrectionNeedsADepth) {
  const std::string e = error_of(kMinimal, {"scheme.gradient_correction=surface"});
  EXPECT_NE(e.find("scheme.gradient_correction_depth"), std::string::npos) << e;
  EXPECT_EQ(error_of(kMinimal, {"scheme.gradient_correction=surface", "scheme.gradient_correction_depth=0.1"}), "");
  EXPECT_EQ(error_of(kMinimal, {"scheme.gradient_correction=all"}), "");
}

TEST(Config, MissingKeyNamesIt) {
  const std::string e = error_of("[time]\nend = 1.0\n[particles]\nh_over_dp = 1.2\n");
  EXPECT_NE(e.find("particles.dp"), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  EXPECT_NE(e.find("my.toml"), std::string::npos) << e;
}

TEST(Config, WrongTypeNamesKeyLineAndValue) {
  std::string text = kMinimal;
  text.replace(text.find("dp = 0.01"), 9, "dp = \"fine\"");
  const std::string e = error_of(text);
  EXPECT_NE(e.find("my.toml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("particles.dp"), std::string::npos) << e;
  EXPECT_NE(e.find("'fine'"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;
}

TEST(Config, OutOfRangeValue) {
  const std::string e = error_of(kMinimal, {"particles.dp=-0.005"});
  EXPECT_NE(e.find("--set particles.dp=-0.005"), std::string::npos) << e;
  EXPECT_NE(e.find("must be > 0"), std::string::npos) << e;
  EXPECT_NE(error_of(kMinimal, {"scheme.name=magic"}).find("must be one of"), std::string::npos);
  EXPECT_NE(error_of(kMinimal, {"walls.beta=0"}).find("walls.beta"), std::string::npos);
}

TEST(Config, UnknownKeyIsAnError) {
  const std::string e = error_of(std::string(kMinimal) + "[fluid]\nrho = 1000.0\n");
  EXPECT_NE(e.find("fluid.rho"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("my.toml:8"), std::string::npos) << e;
  EXPECT_NE(error_of(kMinimal, {"particles.dpp=1"}).find("unknown key"), std::string::npos);
  EXPECT_NE(
      error_of(std::string(kMinimal) + "[[water]]\npolygon = [[0,0],[1,0],[1,1]]\ndepth = 2\n").find("water[1].depth"),
      std::string::npos);
}

TEST(Config, SyntaxErrorNamesLine) {
  const std::string e = error_of("[time]\nend = = 1\n");
  EXPECT_NE(e.find("my.toml:2"), std::string::npos) << e;
}

TEST(Config, OverridesApply) {
  Config c = Config::from_string(kMinimal, "my.toml");
  c.set("particles.dp=0.005");
  c.set("fluid.c0=20");
  c.set("scheme.name=\"conventional\"");
  const Scene s = read_scene(c);
  EXPECT_DOUBLE_EQ(s.particles.dp, 0.005);
  EXPECT_DOUBLE_EQ(s.fluid.c0, 20.0);
  EXPECT_EQ(s.scheme.name, SchemeKind::conventional);
  EXPECT_THROW(c.set("no-equals-sign"), InputError);
}

TEST(Config, BuiltinScenesAreValid) {
  ASSERT_FALSE(builtin_scenes().empty());
  for (const auto& b : builtin_scenes()) {
    Config c = open_scene(b.name, {});
    const Scene s = read_scene(c);
    EXPECT_EQ(s.name, b.name);
  }
  EXPECT_THROW(open_scene("no-such-scene", {}), InputError);
}

TEST(Config, OnPaddleGaugeNeedsAWaveMaker) {
  const std::string e =
      error_of(std::string(kMinimal) + "[[gauges.point]]\nname = \"W1\"\nx = 0.0\non_paddle = true\n");
  EXPECT_NE(e.find("gauges.point[0].on_paddle"), std::string::npos) << e;
  EXPECT_NE(e.find("wave maker"), std::string::npos) << e;
}

TEST(Config, ReflectionSpanNeedsAPairAndThreeGauges) {
  const std::string gauges = std::string(kMinimal) +
                             "[gauges]\nreflection_span = 0.2\n[[gauges.point]]\nname = \"W2\"\nx = 1.0\n"
                             "[[gauges.point]]\nname = \"W3\"\nx = 2.0\n";
  std::string e = error_of(gauges);
  EXPECT_NE(e.find("gauges.reflection_span"), std::string::npos) << e;
  EXPECT_NE(e.find("reflection_pair"), std::string::npos) << e;
  // W2 alone within 0.2 m of W2 (W3 is 1 m away).
  e = error_of(gauges, {"gauges.reflection_pair=[\"W2\", \"W3\"]"});
  EXPECT_NE(e.find("gauges.reflection_span"), std::string::npos) << e;
  EXPECT_NE(e.find("finds 1 gauge(s) within 0.2 m of 'W2'"), std::string::npos) << e;
  // An array 0.1 m apart gives five positions within 0.2 m, W2 and "x=1.000"
  // counted once.
  Config c = Config::from_string(gauges, "my.toml");
  for (const char* set : {"gauges.reflection_pair=[\"W2\", \"W3\"]", "gauges.array_spacing=0.1",
                          "gauges.array_from=0.5", "gauges.array_to=1.5"})
    c.set(set);
  const Scene sc = read_scene(c);
  const auto span = reflection_span_gauges(sc.gauges);
  ASSERT_EQ(span.size(), 5u);
  EXPECT_EQ(sc.gauges.points[span.front()].name, "W2");
  for (const auto i : span) EXPECT_LE(std::abs(sc.gauges.points[i].x - 1.0), 0.2 + 1e-9);
}

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(SceneReference, IsCurrent) {
  // docs/scenes.md is generated from its template and the key tables; a key
  // added, renamed or re-defaulted without regenerating it fails here
  // (`cmake --build --preset release --target scene-reference`).
  const std::string tmpl = slurp(std::string(REEFSPH_SOURCE_DIR) + "/docs/scenes.md.in");
  ASSERT_FALSE(tmpl.empty());
  EXPECT_EQ(scene_reference(tmpl), slurp(std::string(REEFSPH_SOURCE_DIR) + "/docs/scenes.md"));
  EXPECT_THROW(scene_reference("@keys no-such-section@\n"), std::invalid_argument);
}

TEST(SceneReport, EveryKeyOfATableIsReportedAndReadsBack) {
  // The report of a scene is TOML that reads back to the same values: every
  // key of every table appears once, with its resolved value.
  Config c = open_scene("reef-tank", {"scheme.name=conventional", "parallel.initial=equal-width"});
  const Scene s = read_scene(c);
  const Report r = scene_report(s);
  const toml::table t = toml::parse(toml_text(r));
  EXPECT_EQ(t["scheme"]["name"].value<std::string>(), "conventional");
  EXPECT_EQ(t["scheme"]["shepard_interval"].value<long>(), 0);
  EXPECT_EQ(t["parallel"]["initial"].value<std::string>(), "equal-width");
  EXPECT_EQ(t["wave"]["case"].value<std::string>(), "A4");
  EXPECT_EQ(t["particles"]["dp"].value<double>(), s.particles.dp);
  EXPECT_EQ(t["time"].as_table()->size(), TimeParams::keys().size());
  EXPECT_EQ(t["scheme"].as_table()->size(), SchemeParams::keys().size());
  EXPECT_EQ(t["wave"].as_table()->size(), WaveParams::keys().size());
  // Array gauges sit on round positions: no binary noise (0.1 + 2 x 0.1).
  bool found = false;
  for (const auto& g : s.gauges.points)
    if (g.name == "x=0.300") {
      found = true;
      EXPECT_EQ(g.x, 0.3);
    }
  EXPECT_TRUE(found);
}

TEST(SceneReport, ValuesPrintInTheirShortestExactForm) {
  EXPECT_EQ(toml_text(Value(0.1)), "0.1");
  EXPECT_EQ(toml_text(Value(50.0)), "50.0");  // a TOML float needs its point
  EXPECT_EQ(toml_text(Value(1e-5)), "1e-05");
  EXPECT_EQ(toml_text(Value(20L)), "20");
  EXPECT_EQ(toml_text(Value(std::string("a \"b\""))), "\"a \\\"b\\\"\"");
  EXPECT_EQ(toml_text(Value(std::vector<Vec2>{Vec2(0.0, 0.5), Vec2(1.0, 0.0)})), "[[0.0, 0.5], [1.0, 0.0]]");
  EXPECT_EQ(toml::parse("v = " + toml_text(Value(0.1 + 0.2)))["v"].value<double>(), 0.1 + 0.2);
}

TEST(Config, AutoSoundSpeedIsTenTimesTheFastestFlow) {
  // Without a wave maker: 10 sqrt(2 g H) over the water's height (0.1 m in
  // kMinimal), the speed of water falling through it, so that (U/c0)^2, the
  // density variation of weak compressibility, is 1%; but no less than
  // 30 sqrt(g D) over the deepest water, so that still water compresses by
  // g D / c0^2 = 0.11% (a tank at 0.5% read its pressure 1.2% high after a
  // minute, at 0.25% 1.0%). Here the second wins: 30 sqrt(g 0.1) = 29.7
  // against 10 sqrt(2 g 0.1) = 14.0.
  Config c = Config::from_string(kMinimal, "my.toml");
  c.set("fluid.c0=auto");
  const Scene s = read_scene(c);
  EXPECT_TRUE(s.fluid.c0_auto);
  EXPECT_DOUBLE_EQ(s.fluid.c0, 30.0 * std::sqrt(9.81 * 0.1));
  EXPECT_NEAR(s.fluid.g * 0.1 / (s.fluid.c0 * s.fluid.c0), 1.0 / 900.0, 1e-12);
  EXPECT_NE(s.fluid.c0_basis.find("sqrt(2 g H)"), std::string::npos) << s.fluid.c0_basis;
  EXPECT_NE(s.fluid.c0_basis.find("30 sqrt(g D)"), std::string::npos) << s.fluid.c0_basis;
  // (Where the water's height is its depth, as in a dam break, the second
  // always wins: 10 sqrt(2) = 14.1 < 30.)
  // With particles weighed as their initial density (delta-plus's
  // particles.mass), whose still tank holds its pressure for a minute at 15
  // sqrt(g D) (perf/still-water.md), the floor is 15 sqrt(g D): 0.44%.
  // With the wave maker: the reef tank's wave (A4, T = 2 s, 0.35 m deep:
  // L = 3.48 m, celerity 1.74 m/s, 10 x = 17.4 m/s; its orbital speed at the
  // crest, H omega / (2 tanh(K d)), is 0.16 m/s) is slower than 15 sqrt(g
  // 0.35) = 27.8 m/s, and the tank's deepest water (0.35 m) decides.
  Config r = open_scene("reef-tank", {"fluid.c0=auto"});
  const Scene t = read_scene(r);
  ASSERT_EQ(t.particles.mass, ParticleMass::initial_density);
  const double omega = 2.0 * std::numbers::pi / t.wave.period;
  EXPECT_LT(10.0 * omega / wave_number(omega, t.wave.depth, t.fluid.g), t.fluid.c0);
  EXPECT_NEAR(t.fluid.c0, 15.0 * std::sqrt(9.81 * 0.35), 1e-9);
  EXPECT_NE(t.fluid.c0_basis.find("15 sqrt(g D)"), std::string::npos) << t.fluid.c0_basis;
  Config r0 = open_scene("reef-tank", {"fluid.c0=auto", "particles.mass=rho0"});
  EXPECT_NEAR(read_scene(r0).fluid.c0, 30.0 * std::sqrt(9.81 * 0.35), 1e-9);
  EXPECT_NE(t.fluid.c0_basis.find("celerity"), std::string::npos) << t.fluid.c0_basis;
  // The paper's cases keep the numbers their scenes give.
  Config paper = open_scene("reef-tank", {});
  EXPECT_EQ(read_scene(paper).fluid.c0, 20.0);
  // Any other string is bad input naming the key.
  const std::string e = error_of(kMinimal, {"fluid.c0=fast"});
  EXPECT_NE(e.find("fluid.c0"), std::string::npos) << e;
  EXPECT_NE(e.find("a number or \"auto\""), std::string::npos) << e;
}

// time.dt_factor = "auto" takes the scheme's factor on its integrator: 2.5
// times or more below the largest its dam break survives in the stability
// map (conventional 0.25; improved 0.775, delta-plus 0.875 on symplectic
// Euler, 0.2125 and 0.4375 on the leap-frog; perf/accuracy/README.md) and no
// larger than the standing wave's accuracy allows (delta-plus loses 0.95% per
// period at 0.2, 1.11% at 0.3).
TEST(Config, AutoTimeStepFactorIsTheSchemesOwn) {
  struct Case {
    const char* name;
    const char* integrator;  // nullptr: the scheme's default (delta-plus: the leap-frog)
    double factor;
  };
  for (const auto& [name, integrator, factor] :
       {Case{"conventional", nullptr, 0.1}, Case{"improved", nullptr, 0.2}, Case{"delta-plus", nullptr, 0.175},
        Case{"improved", "leap-frog", 0.08}, Case{"delta-plus", "symplectic-euler", 0.2}}) {
    Config c = Config::from_string(kMinimal, "my.toml");
    c.set(std::string("scheme.name=") + name);
    if (integrator) c.set(std::string("scheme.integrator=") + integrator);
    c.set("time.dt_factor=auto");
    const Scene s = read_scene(c);
    EXPECT_TRUE(s.time.dt_factor_auto) << name;
    EXPECT_DOUBLE_EQ(s.time.dt_factor, factor) << name;
    EXPECT_NE(s.time.dt_factor_basis.find("dam break"), std::string::npos) << s.time.dt_factor_basis;
    EXPECT_DOUBLE_EQ(s.dt(), factor * std::min(s.h() / s.fluid.c0, std::sqrt(s.h() / s.fluid.g))) << name;
  }
  const std::string e = error_of(kMinimal, {"time.dt_factor=big"});
  EXPECT_NE(e.find("time.dt_factor"), std::string::npos) << e;
}

TEST(Config, ClosedPolygonIsNotSelfIntersecting) {
  // Repeating the first point at the end closes a polygon; it must not read
  // as an edge that meets the first one (tests/bad-scenes holds the polygon
  // that does cross itself).
  std::string text = kMinimal;
  const std::string open = "[0.0, 0.1]]";
  text.replace(text.find(open), open.size(), "[0.0, 0.1], [0.0, 0.0]]");
  EXPECT_EQ(error_of(text), "");
  std::string bow = kMinimal;
  const std::string square = "[[0.0, 0.0], [0.1, 0.0], [0.1, 0.1], [0.0, 0.1]]";
  bow.replace(bow.find(square), square.size(), "[[0.0, 0.0], [0.1, 0.1], [0.1, 0.0], [0.0, 0.1]]");
  EXPECT_NE(error_of(bow).find("crosses itself"), std::string::npos) << error_of(bow);
}
