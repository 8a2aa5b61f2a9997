// Stochastic progressive photon mapping: consistent (it approaches `path`'s image as
// iterations add up, where path tracing finds the light), sharper caustics than either
// unidirectional method can find, and deterministic on any thread count.
#include "snell/integrators/sppm.h"

#include <gtest/gtest.h>

#include <atomic>

#include "snell/render/renderer.h"
#include "snell/scene/input_error.h"
#include "test_util.h"

namespace snell {
namespace {

Color mean(const Image& im) {
    Color m;
    for (const Color& c : im.pixels) m += c;
    return m / double(im.pixels.size());
}

// A floor and a back wall, a ball, and a square lamp over them.
std::string room(const std::string& integrator, int spp) {
    return "version: 1\nimage: {width: 20, height: 16}\n"
           "camera: {position: [0, 1.2, 4], look_at: [0, 0.6, 0], fov: 45}\n"
           "render: {integrator: " +
           integrator + ", samples: " + std::to_string(spp) + R"(, max_depth: 4}
materials:
  white: {type: diffuse, reflectance: 0.7}
  lamp: {type: diffuse, reflectance: 0, emission: [8, 8, 8]}
objects:
  - {type: mesh, material: white, positions: [[-3,0,-2],[3,0,-2],[3,0,3],[-3,0,3]], indices: [[0,3,2,1]]}
  - {type: mesh, material: white, positions: [[-3,0,-2],[3,0,-2],[3,3,-2],[-3,3,-2]], indices: [[0,1,2,3]]}
  - {type: sphere, center: [0.5, 0.5, 0], radius: 0.5, material: white}
  - {type: mesh, material: lamp, positions: [[-0.5,2.5,-0.5],[0.5,2.5,-0.5],[0.5,2.5,0.5],[-0.5,2.5,0.5]], indices: [[0,1,2,3]]}
)";
}

TEST(Sppm, ApproachesPathTracingsImageAsIterationsAddUp) {
    Color path = mean(test::render_text(room("path", 512)));
    Color sppm = mean(test::render_text(room("sppm", 256)));
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sppm[c], path[c], 0.03 * path[c]) << c;
}

TEST(Sppm, SeesThePointLightsCausticThroughTheGlass) {
    // Looking straight down through a glass ball at the floor under it, lit by a point
    // light above: the floor there is lit only through the ball. Neither path tracing
    // (no camera path reaches a point light through glass) nor bdpt (the floor point is
    // between two specular chains) can find that light; photons can.
    std::string scene = R"(version: 1
image: {width: 16, height: 16}
camera: {position: [0, 3, 0], look_at: [0, 0, 0], up: [0, 0, -1], fov: 30}
render: {samples: 32, max_depth: 6, photons: 20000}
lights: [{type: point, position: [0, 4, 0], intensity: 20}]
objects:
  - {type: mesh, positions: [[-3,0,-3],[3,0,-3],[3,0,3],[-3,0,3]], indices: [[0,3,2,1]], material: {type: diffuse, reflectance: 0.8}}
  - {type: sphere, center: [0, 1.2, 0], radius: 0.5, material: {type: dielectric, ior: 1.5}}
)";
    auto with = [&](const char* integrator) {
        auto s = test::scene_from(scene);
        s->options.integrator = integrator;
        return test::render_scene(*s);
    };
    Image sppm = with("sppm"), bdpt = with("bdpt");
    auto centre = [](const Image& im) {
        Color c;
        for (int y = 6; y <= 9; ++y)
            for (int x = 6; x <= 9; ++x) c += im.at(x, y);
        return c.average() / 16;
    };
    double open = sppm.at(0, 0).average();
    EXPECT_NEAR(open, bdpt.at(0, 0).average(), 0.1 * open);  // the floor lit directly
    EXPECT_GT(centre(sppm), 2 * open);
    EXPECT_LT(centre(bdpt), 0.5 * open);
}

TEST(Sppm, TheSameImageOnAnyThreadCount) {
    auto scene = test::scene_from(room("sppm", 4));
    scene->options.threads = 1;
    ASSERT_TRUE(scene->prepare());
    Film one = render_film(*scene, RenderRequest{});
    scene->options.threads = 2;
    Film two = render_film(*scene, RenderRequest{});
    EXPECT_TRUE(one == two);
    // Its iterations depend on each other: a range that does not start at 0 is refused.
    RenderRequest later;
    later.first_sample = 2;
    EXPECT_THROW(render_film(*scene, later), InputError);
}

// Progressive: a render in passes that stops after any pass, resumed from the film and
// the integrator's state it left, ends bit for bit at the film of one uninterrupted
// render (the radii, photon counts and sums continue exactly); a state that is not the
// one for where the render resumes is refused.
TEST(Sppm, ResumingAfterAnyPassGivesTheUninterruptedFilm) {
    auto scene = test::scene_from(room("sppm", 10));
    ASSERT_TRUE(scene->prepare());
    RenderRequest whole;
    whole.aovs = kAovDepth;
    Film reference = render_film(*scene, whole);
    for (int passes = 1; passes <= 3; ++passes) {
        SCOPED_TRACE(passes);
        std::atomic<bool> stop{false};
        int seen = 0;
        Film kept;
        uint64_t next = 0;
        std::string state;
        RenderRequest first = whole;
        first.stop = &stop;
        first.on_pass = [&](const PassInfo& pass) {
            if (++seen < passes) return;
            kept = pass.film, next = pass.next_sample, state = pass.integrator_state();
            stop = true;
        };
        RenderStats st;
        render_film(*scene, first, &st);
        ASSERT_EQ(next, (uint64_t(1) << passes) - 1);
        EXPECT_EQ(st.integrator_state, state);
        EXPECT_FALSE(state.empty());
        RenderRequest rest = whole;
        rest.first_sample = next;
        rest.resume = &kept;
        rest.resume_state = &state;
        EXPECT_TRUE(render_film(*scene, rest) == reference) << "the resumed film differs";
        // The state of another iteration, or none, cannot continue it.
        std::string none;
        rest.resume_state = &none;
        EXPECT_THROW(render_film(*scene, rest), InputError);
        rest.first_sample = next + 1;
        rest.resume_state = &state;
        EXPECT_THROW(render_film(*scene, rest), InputError);
        std::string cut = state.substr(0, state.size() - 8);
        rest.first_sample = next;
        rest.resume_state = &cut;
        EXPECT_THROW(render_film(*scene, rest), InputError);
    }
}

}  // namespace
}  // namespace snell
