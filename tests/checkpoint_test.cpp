// Checkpoints: a render stopped after any pass and resumed from its checkpoint file
// makes bit for bit the film of one uninterrupted render; damaged, truncated or foreign
// checkpoints are refused with a reason, never half read; and through the command line,
// renders interrupted by SIGINT at random moments resume to the same EXR.
#include "snell/render/checkpoint.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "snell/image/image_io.h"
#include "snell/math/random.h"
#include "snell/render/renderer.h"
#include "snell/scene/input_error.h"
#include "test_util.h"

namespace snell {
namespace {

const char* kScene = R"(version: 1
image: {width: 24, height: 16}
camera: {position: [0, 1, 5], look_at: [0, 0.5, 0], fov: 50}
render: {integrator: path, samples: 12, max_depth: 4, seed: 7}
lights: [{type: point, position: [2, 4, 3], intensity: 20}]
materials:
  glossy: {type: conductor, roughness: 0.3}
objects:
  - {type: plane}
  - {type: sphere, center: [0, 0.7, 0], radius: 0.7, material: glossy}
  - {type: sphere, center: [1.4, 0.4, 0.5], radius: 0.4, material: {type: dielectric, ior: 1.5}}
)";

std::string bytes_of(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(Checkpoint, ResumingAfterAnyPassGivesTheUninterruptedFilm) {
    auto scene = test::scene_from(kScene);
    ASSERT_TRUE(scene->prepare());
    RenderRequest whole;
    whole.aovs = kAovAlbedo | kAovVariance;
    Film reference = render_film(*scene, whole);
    const uint64_t hash = checkpoint_hash(kScene, scene->options, whole.aovs);
    std::string path = test::temp_dir() + "/resume.ckpt";
    // Passes hold 1, 2, 4, 8 ... samples: stopping after pass k leaves 1, 3, 7 of 12.
    for (int passes = 1; passes <= 3; ++passes) {
        SCOPED_TRACE(passes);
        std::atomic<bool> stop{false};
        int seen = 0;
        RenderRequest first = whole;
        first.stop = &stop;
        first.on_pass = [&](const PassInfo& pass) {
            const Film& film = pass.film;
            uint64_t next = pass.next_sample;
            if (++seen == passes) {
                CheckpointState st;
                st.scene_hash = hash, st.next_sample = next, st.end_sample = 12;
                st.sampler_samples = 12;
                write_checkpoint(path, st, film);
                stop = true;
            }
        };
        RenderStats st;
        Film partial = render_film(*scene, first, &st);
        EXPECT_TRUE(st.interrupted);
        EXPECT_EQ(st.next_sample, (uint64_t(1) << passes) - 1);

        Checkpoint c = read_checkpoint(path);
        EXPECT_EQ(c.state.scene_hash, hash);
        EXPECT_EQ(c.state.next_sample, st.next_sample);
        EXPECT_EQ(c.state.end_sample, 12u);
        EXPECT_EQ(c.state.sampler_samples, 12u);
        EXPECT_FALSE(c.state.open_ended);
        EXPECT_TRUE(c.film == partial);
        RenderRequest rest = whole;
        rest.first_sample = c.state.next_sample;
        rest.end_sample = 12;
        rest.resume = &c.film;
        RenderStats st2;
        Film resumed = render_film(*scene, rest, &st2);
        EXPECT_FALSE(st2.interrupted);
        EXPECT_EQ(st2.next_sample, 12u);
        EXPECT_TRUE(resumed == reference) << "the resumed film differs";
    }
}

// A distributed render's rank 0 merges tiles as they come, so its periodic checkpoints
// may hold more samples of some tiles than of others; resuming one (in one process,
// with or without passes) brings the tiles behind up first and ends, bit for bit, at
// the uninterrupted film.
TEST(Checkpoint, ATileByTileCheckpointResumesToTheUninterruptedFilm) {
    std::string text = kScene;
    text.replace(text.find("width: 24, height: 16"), 21, "width: 40, height: 36");
    auto scene = test::scene_from(text);
    ASSERT_TRUE(scene->prepare());
    RenderRequest whole;
    whole.aovs = kAovDepth | kAovVariance;
    Film reference = render_film(*scene, whole);
    const int tiles = tile_count(40, 36);
    ASSERT_EQ(tiles, 9);
    std::vector<uint64_t> at(static_cast<size_t>(tiles));
    Rng rng(5);
    for (uint64_t& n : at) n = 2 + uint64_t(rng.uniform() * 9);  // 2 ... 10 of 12
    std::atomic<int> next{0};
    TileQueue queue;
    queue.next = [&] {
        int t = next.fetch_add(1);
        return t < tiles ? WorkItem{t, 0, at[size_t(t)]} : WorkItem{};
    };
    queue.finished = [](const WorkItem&, Film&) {};
    RenderRequest part = whole;
    part.tiles = &queue;
    Film partial = render_film(*scene, part);
    CheckpointState st;
    st.scene_hash = 1, st.end_sample = 12, st.sampler_samples = 12;
    st.next_sample = *std::min_element(at.begin(), at.end());
    st.tile_next = at;
    std::string path = test::temp_dir() + "/tiles.ckpt";
    write_checkpoint(path, st, partial);
    Checkpoint c = read_checkpoint(path);
    EXPECT_EQ(c.state.tile_next, at);
    EXPECT_TRUE(c.film == partial);
    for (bool passes : {false, true}) {
        SCOPED_TRACE(passes ? "in passes" : "at once");
        RenderRequest rest = whole;
        rest.first_sample = c.state.next_sample;
        rest.end_sample = 12;
        rest.resume = &c.film;
        rest.resume_tiles = &c.state.tile_next;
        std::vector<uint64_t> nexts;
        if (passes)
            rest.on_pass = [&](const PassInfo& pass) {
                nexts.push_back(pass.next_sample);
            };
        RenderStats rs;
        Film resumed = render_film(*scene, rest, &rs);
        EXPECT_EQ(rs.next_sample, 12u);
        EXPECT_TRUE(resumed == reference) << "the resumed film differs";
        if (passes) {  // the catch-up to the most any tile held, then passes from there
            ASSERT_FALSE(nexts.empty());
            EXPECT_EQ(nexts.front(), *std::max_element(at.begin(), at.end()));
            EXPECT_EQ(nexts.back(), 12u);
        }
    }
    // A tile table that does not match the image is refused, as is one ahead of its end.
    st.tile_next.pop_back();
    EXPECT_THROW(write_checkpoint(path, st, partial), ImageError);
    RenderRequest ahead = whole;
    std::vector<uint64_t> over(size_t(tiles), 13);
    ahead.first_sample = 2, ahead.end_sample = 12;
    ahead.resume = &partial, ahead.resume_tiles = &over;
    EXPECT_THROW(render_film(*scene, ahead), InputError);
}

TEST(Checkpoint, TheHashSeesEverySettingThatChangesPixels) {
    auto scene = test::scene_from(kScene);
    RenderOptions o = scene->options;
    uint64_t h = checkpoint_hash(kScene, o, 0);
    EXPECT_EQ(h, checkpoint_hash(kScene, o, 0));
    RenderOptions other = o;
    other.seed = 8;
    EXPECT_NE(h, checkpoint_hash(kScene, other, 0));
    other = o;
    other.width = 25;
    EXPECT_NE(h, checkpoint_hash(kScene, other, 0));
    other = o;
    other.sampler = "independent";
    EXPECT_NE(h, checkpoint_hash(kScene, other, 0));
    EXPECT_NE(h, checkpoint_hash(kScene, o, kAovDepth));
    EXPECT_NE(h, checkpoint_hash(std::string(kScene) + "#", o, 0));
    // What cannot change a pixel may change between the runs.
    other = o;
    other.threads = 1;
    other.accelerator = "grid";
    other.samples = 99;
    other.exposure = 2;
    EXPECT_EQ(h, checkpoint_hash(kScene, other, 0));
}

TEST(Checkpoint, DamagedAndTruncatedFilesAreRefused) {
    Film film(5, 3, kAovDepth);
    for (int i = 0; i < 15; ++i) film.add_sample(i % 5, i / 5, Color(0.1 * i), 1);
    std::string good = test::temp_dir() + "/good.ckpt";
    CheckpointState state;
    state.scene_hash = 42, state.next_sample = 3, state.end_sample = 9;
    state.sampler_samples = 9, state.open_ended = true;
    write_checkpoint(good, state, film);
    std::string bytes = bytes_of(good);
    Checkpoint c = read_checkpoint(good);
    EXPECT_TRUE(c.film == film);
    EXPECT_TRUE(c.state.open_ended);
    EXPECT_EQ(c.state.sampler_samples, 9u);
    std::string bad = test::temp_dir() + "/bad.ckpt";
    auto refused = [&](const std::string& data, const char* why) {
        std::ofstream(bad, std::ios::binary) << data;
        try {
            read_checkpoint(bad);
            ADD_FAILURE() << "accepted a checkpoint that is " << why;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("cannot resume from '" + bad + "'"),
                      std::string::npos)
                << e.what();
        }
    };
    Rng rng(2024);
    for (int k = 0; k < 40; ++k) {
        size_t n = size_t(rng.uniform() * bytes.size());
        refused(bytes.substr(0, n), "truncated");
        std::string flipped = bytes;
        size_t at = size_t(rng.uniform() * bytes.size());
        flipped[at] = char(flipped[at] ^ (1 + int(rng.uniform() * 255)));
        refused(flipped, "damaged");
    }
    refused("", "empty");
    refused("P6\n1 1\n255\nabc", "an image");
    refused(std::string(bytes.size(), '\0'), "zeros");
    refused(bytes + "x", "longer than written");
}

// Through the command line: SIGINT at a random moment, exit status 3 (or 0 if the render
// was done), then --resume; the EXR is the uninterrupted render's, byte for byte. The
// signal comes once the first checkpoint exists: before main() installs its handlers
// (a slow start under a sanitizer on a loaded machine) SIGINT kills as it should.
TEST(Checkpoint, RendersInterruptedBySignalsResumeBitForBit) {
    std::string dir = test::temp_dir();
    std::string scene = dir + "/interrupt.yaml";
    {
        std::string text = kScene;
        text.replace(text.find("samples: 12"), 11, "samples: 400");
        text.replace(text.find("width: 24, height: 16"), 21, "width: 64, height: 48");
        std::ofstream(scene) << text;
    }
    std::string snell = SNELL_BINARY;
    std::string whole = dir + "/whole.exr";
    ASSERT_EQ(test::run(snell + " render " + scene + " -o " + whole + " --quiet"), 0);
    Rng rng(77);
    int interrupted = 0;
    for (int trial = 0; trial < 3; ++trial) {
        SCOPED_TRACE(trial);
        std::string out = dir + "/part.exr", ck = dir + "/part.ckpt";
        std::remove(ck.c_str());
        char delay[32];
        std::snprintf(delay, sizeof delay, "%.2f", 0.5 * rng.uniform());
        std::string output;
        int status = test::run(
            "sh -c '" + snell + " render " + scene + " -o " + out + " --checkpoint " +
                ck + " --checkpoint-every 0.05 --quiet & p=$!; while [ ! -e " + ck +
                " ] && kill -0 $p 2>/dev/null; do sleep 0.01; done; sleep " + delay +
                "; kill -INT $p; wait $p; exit $?'",
            &output);
        ASSERT_TRUE(status == 3 || status == 0) << status << " " << output;
        interrupted += status == 3;
        ASSERT_EQ(test::run(snell + " render " + scene + " -o " + out + " --resume " +
                                ck + " --quiet",
                            &output),
                  0)
            << output;
        EXPECT_EQ(bytes_of(out), bytes_of(whole)) << "trial " << trial;
    }
    EXPECT_GT(interrupted, 0) << "no trial was interrupted: the render is too fast";
    // Another seed is another render: refused.
    std::string output;
    EXPECT_EQ(test::run(snell + " render " + scene + " -o " + dir +
                            "/x.exr --seed 8 --resume " + dir + "/part.ckpt",
                        &output),
              2);
    EXPECT_NE(output.find("belongs to another scene or other render options"),
              std::string::npos)
        << output;
}

// A stratified sampler lays out its strata by the sample count: a resume without
// --samples builds it from the count the render began with (the scene says 12, the first
// run asked 40). A checkpoint of a render a time limit stopped without --samples does
// not say how far to go: resuming it needs --samples or --time-limit.
TEST(Checkpoint, ResumesKeepTheSamplerAndAskHowFarToGo) {
    std::string dir = test::temp_dir(), snell = SNELL_BINARY;
    std::string scene = dir + "/strata.yaml";
    std::ofstream(scene) << kScene;
    std::string whole = dir + "/strata_whole.exr", part = dir + "/strata_part.exr",
                ck = dir + "/strata.ckpt", log;
    std::string common = " --sampler stratified --quiet";
    ASSERT_EQ(
        test::run(snell + " render " + scene + " -o " + whole + " --samples 40" + common),
        0);
    // The shortest time limit stops after the first pass (1 sample per pixel).
    ASSERT_EQ(
        test::run(snell + " render " + scene + " -o " + part +
                      " --samples 40 --time-limit 0.000001 --checkpoint " + ck + common,
                  &log),
        0)
        << log;
    EXPECT_LT(read_checkpoint(ck).state.next_sample, 40u);
    ASSERT_EQ(
        test::run(snell + " render " + scene + " -o " + part + " --resume " + ck + common,
                  &log),
        0)
        << log;
    EXPECT_EQ(bytes_of(part), bytes_of(whole));

    std::string open = dir + "/open.ckpt";
    ASSERT_EQ(test::run(snell + " render " + scene + " -o " + part +
                        " --time-limit 0.000001 --checkpoint " + open + common),
              0);
    EXPECT_TRUE(read_checkpoint(open).state.open_ended);
    EXPECT_EQ(test::run(snell + " render " + scene + " -o " + part + " --resume " + open +
                            common,
                        &log),
              2);
    EXPECT_NE(log.find("without --samples or --time-limit"), std::string::npos) << log;
    EXPECT_EQ(test::run(snell + " render " + scene + " -o " + part + " --resume " + open +
                        " --samples 20" + common),
              0);
}

}  // namespace
}  // namespace snell
