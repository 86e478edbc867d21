// The argument parser the samples and the sinew command share (samples/common/cli.*): values,
// ranges, every flag taken once, and the one-line error texts the commands print.
#include "cli.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

using namespace sinew;

namespace {

std::string error_of(auto&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

cli::Args args_of(std::vector<std::string_view> list) { return cli::Args(list); }

}  // namespace

TEST(CliNumbers, WholeNumbersInRange) {
    EXPECT_EQ(cli::parse_int("--frames", "12", 1, 100), 12);
    EXPECT_EQ(cli::parse_int("--frames", "-3", -5, 5), -3);
    EXPECT_EQ(error_of([] { cli::parse_int("--frames", "0", 1, 100); }), "--frames: '0' is outside 1..100");
    EXPECT_EQ(error_of([] { cli::parse_int("--frames", "12x", 1, 100); }), "--frames: '12x' is not a whole number");
    EXPECT_EQ(error_of([] { cli::parse_int("--frames", "", 1, 100); }), "--frames: '' is not a whole number");
    EXPECT_EQ(error_of([] { cli::parse_int("--frames", "99999999999", 1, 100); }),
              "--frames: '99999999999' is not a whole number");
}

TEST(CliNumbers, FiniteDecimals) {
    EXPECT_DOUBLE_EQ(cli::parse_double("--time", "0.25"), 0.25);
    EXPECT_DOUBLE_EQ(cli::parse_double("--time", "-1e3"), -1000.0);
    for (const char* bad : {"inf", "nan", "1.5s", "", "1,5"})
        EXPECT_EQ(error_of([&] { cli::parse_double("--time", bad); }),
                  std::string("--time: '") + bad + "' is not a finite number");
}

TEST(CliNumbers, SizesAndLists) {
    const cli::Size s = cli::parse_size("--size", "640x480");
    EXPECT_EQ(s.width, 640);
    EXPECT_EQ(s.height, 480);
    EXPECT_EQ(error_of([] { cli::parse_size("--size", "640"); }), "--size: '640' is not WIDTHxHEIGHT");
    EXPECT_EQ(error_of([] { cli::parse_size("--size", "x480"); }), "--size: 'x480' is not WIDTHxHEIGHT");
    EXPECT_EQ(error_of([] { cli::parse_size("--size", "0x480"); }), "--size: '0x480' must be 1..16384 pixels on each side");
    EXPECT_EQ(error_of([] { cli::parse_size("--size", "640x16385"); }),
              "--size: '640x16385' must be 1..16384 pixels on each side");
    EXPECT_EQ(cli::parse_numbers("--camera", "1,-2,3.5", 3), (std::vector<double>{1, -2, 3.5}));
    EXPECT_EQ(error_of([] { cli::parse_numbers("--camera", "1,2", 3); }), "--camera: '1,2' needs 3 comma-separated numbers");
    EXPECT_EQ(error_of([] { cli::parse_numbers("--camera", "1,,3", 3); }), "--camera: '' is not a finite number");
}

TEST(CliArgs, ValuesBothWaysAndPositionalsInOrder) {
    cli::Args a = args_of({"model.fbx", "--clip", "walk", "--time=1.5", "--skeleton", "second"});
    EXPECT_EQ(a.value("--clip"), "walk");
    EXPECT_EQ(a.value("--time"), "1.5");
    EXPECT_TRUE(a.flag("--skeleton"));
    EXPECT_FALSE(a.flag("--demo"));
    EXPECT_EQ(a.value("--api"), std::nullopt);
    EXPECT_EQ(a.value_or("--api", "gl33"), "gl33");
    EXPECT_EQ(a.positional(), "model.fbx");
    EXPECT_EQ(a.positional(), "second");
    EXPECT_EQ(a.positional(), std::nullopt);
    EXPECT_NO_THROW(a.finish());
}

TEST(CliArgs, AFlagsValueIsNotAPositionalOnceTaken) {
    // Flags first: the value "walk" stays the clip's, not the model's.
    cli::Args a = args_of({"--clip", "walk", "model.fbx"});
    EXPECT_EQ(a.value("--clip"), "walk");
    EXPECT_EQ(a.positional(), "model.fbx");
}

TEST(CliArgs, EveryProblemIsOneLineNamingTheFlag) {
    EXPECT_EQ(error_of([] { args_of({"--clip", "a", "--clip", "b"}).value("--clip"); }), "--clip: given twice");
    EXPECT_EQ(error_of([] { args_of({"--clip=a", "--clip", "b"}).value("--clip"); }), "--clip: given twice");
    EXPECT_EQ(error_of([] { args_of({"--skeleton", "--skeleton"}).flag("--skeleton"); }), "--skeleton: given twice");
    EXPECT_EQ(error_of([] { args_of({"--clip"}).value("--clip"); }), "--clip: needs a value");
    EXPECT_EQ(error_of([] { args_of({"--frmes", "3"}).finish(); }), "unknown option '--frmes'");
    EXPECT_EQ(error_of([] {
                  cli::Args a = args_of({"one", "two"});
                  (void)a.positional();
                  a.finish();
              }),
              "unexpected argument 'two'");
    // A value already taken by its flag is not offered again.
    EXPECT_EQ(error_of([] {
                  cli::Args a = args_of({"--frames", "--out", "x"});
                  (void)a.value("--out");
                  (void)a.value("--frames");
              }),
              "--frames: needs a value");
}

TEST(CliArgs, ArgvSkipsTheProgramAndSubcommand) {
    char program[] = "sinew", command[] = "pose", model[] = "m.fbx", obj[] = "--obj=o.obj";
    char* argv[] = {program, command, model, obj};
    cli::Args a(4, argv, 2);
    EXPECT_EQ(a.value("--obj"), "o.obj");
    EXPECT_EQ(a.positional(), "m.fbx");
    EXPECT_NO_THROW(a.finish());
}
