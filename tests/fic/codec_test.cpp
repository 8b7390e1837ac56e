// The coder's properties: one fixed point reached from any start, contractive maps, the
// PSNR the encoder reports, resolution independence, colour, and the arithmetic coder.

#include "fic_test_support.h"

#include "arithmetic_coder.h"

#include <fic/colour.h>
#include <fic/decoder.h>
#include <fic/encoder.h>
#include <fic/file_format.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace {

double psnrAgainst(const engine::Image& original, const engine::Image& decoded) {
    const std::vector<fic::Plane> a = fic::channelPlanes(original), b = fic::channelPlanes(decoded);
    double mse = 0.0;
    for (std::size_t c = 0; c < a.size(); ++c) mse += fic::meanSquaredError(a[c], b[c]);
    return fic::psnrFromMse(mse / double(a.size()));
}

// Bilinear magnification by an integer factor (pixel centres aligned, edges clamped).
engine::Image bilinearUpscale(const engine::Image& image, int factor) {
    engine::Image out(image.width * factor, image.height * factor, image.channels);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            const double sx = std::clamp((x + 0.5) / factor - 0.5, 0.0, double(image.width - 1));
            const double sy = std::clamp((y + 0.5) / factor - 0.5, 0.0, double(image.height - 1));
            const int x0 = int(sx), y0 = int(sy);
            const int x1 = std::min(x0 + 1, image.width - 1), y1 = std::min(y0 + 1, image.height - 1);
            const double fx = sx - x0, fy = sy - y0;
            for (int c = 0; c < image.channels; ++c)
                out.at(x, y)[c] = float((1 - fy) * ((1 - fx) * image.at(x0, y0)[c] + fx * image.at(x1, y0)[c]) +
                                        fy * ((1 - fx) * image.at(x0, y1)[c] + fx * image.at(x1, y1)[c]));
        }
    return out;
}

TEST(FicDecoder, ReachesTheSameImageFromDifferentStartImages) {
    const fic::EncodeResult encoded = fic_test::encodeWithTolerance(fic_test::loadImage("camera_256.png"), 8.0);
    fic::DecodeOptions black;
    black.start = [](int, int) { return 0.0f; };
    black.threshold = 1e-4;
    black.maxIterations = 300;
    fic::DecodeOptions noise = black;
    noise.start = [](int x, int y) { return float((std::uint32_t(x) * 73856093u ^ std::uint32_t(y) * 19349663u) % 256u); };
    const fic::DecodeResult a = fic::decode(encoded.encoded, black), b = fic::decode(encoded.encoded, noise);
    ASSERT_TRUE(a.converged);
    ASSERT_TRUE(b.converged);
    EXPECT_GT(a.iterations, 3);  // the start images are far from the attractor
    float largest = 0.0f;
    for (std::size_t i = 0; i < a.image.pixels.size(); ++i) largest = std::max(largest, std::abs(a.image.pixels[i] - b.image.pixels[i]));
    EXPECT_LT(largest * 255.0f, 0.05f);
}

TEST(FicDecoder, EveryEncodedMapIsAContraction) {
    const fic::EncodeResult encoded = fic_test::encodeWithTolerance(fic_test::loadImage("coffee_256.png"), 6.0);
    const fic::EncodedPlane& plane = encoded.encoded.planes.front();
    std::size_t mapped = 0;
    for (const fic::Transform& t : plane.transforms) {
        ASSERT_LT(std::abs(t.scale()), 1.0);
        mapped += t.scaleIndex != 0 ? 1 : 0;
    }
    EXPECT_GT(mapped, plane.transforms.size() / 2);  // the check is not about flat ranges only
    const fic::PlaneOperator w(plane, encoded.encoded.parameters, 1);
    const double c = w.contractivity();
    ASSERT_LT(c, 1.0);
    // |W f - W g| <= c |f - g| in the sup norm, for random f and g.
    std::mt19937 random(7);
    std::uniform_real_distribution<float> level(0.0f, 255.0f);
    for (int trial = 0; trial < 3; ++trial) {
        std::vector<float> f(std::size_t(w.width()) * std::size_t(w.height())), g(f.size()), wf, wg;
        for (std::size_t i = 0; i < f.size(); ++i) f[i] = level(random), g[i] = level(random);
        w.apply(f, wf);
        w.apply(g, wg);
        double before = 0.0, after = 0.0;
        for (std::size_t i = 0; i < f.size(); ++i) {
            before = std::max(before, double(std::abs(f[i] - g[i])));
            after = std::max(after, double(std::abs(wf[i] - wg[i])));
        }
        EXPECT_LE(after, c * before + 1e-3);
        EXPECT_LT(after, before);
    }
}

TEST(FicEncoder, ReportedPsnrIsThatOfTheDecodedFile) {
    const engine::Image original = fic_test::loadImage("camera_512.png");
    fic::EncodeOptions options;
    options.target = fic::Target::Ratio;
    options.value = 16.0;
    const fic::EncodeResult encoded = fic::encode(original, options);
    EXPECT_LE(encoded.bytes.size(), std::size_t(512 * 512 / 16));
    const std::filesystem::path file = fic_test::outputFolder() / "camera_16.fic";
    fic::writeFile(file, encoded.bytes);
    const fic::DecodeResult decoded = fic::decode(fic::readFile(file));
    EXPECT_NEAR(psnrAgainst(original, decoded.image), encoded.psnr, 0.1);
    EXPECT_GT(encoded.psnr, 29.0);
}

TEST(FicEncoder, PsnrTargetIsMetWithTheSmallestFile) {
    const engine::Image original = fic_test::loadImage("camera_256.png");
    fic::EncodeOptions options;
    options.target = fic::Target::Psnr;
    options.value = 26.0;
    const fic::EncodeResult atTarget = fic::encode(original, options);
    EXPECT_GE(atTarget.psnr, 26.0);
    EXPECT_LT(atTarget.psnr, 26.5);  // not far more than asked for
    options.value = 29.0;
    const fic::EncodeResult better = fic::encode(original, options);
    EXPECT_GE(better.psnr, 29.0);
    EXPECT_GT(better.bytes.size(), atTarget.bytes.size());
    options.value = 90.0;  // out of reach: the best the coder can do
    EXPECT_GT(fic::encode(original, options).psnr, better.psnr);
}

TEST(FicDecoder, DecodesAtAnyScale) {
    const fic::EncodeResult encoded = fic_test::encodeWithTolerance(fic_test::loadImage("coffee_256.png"), 8.0);
    for (const double scale : {0.5, 1.5, 2.0, 4.0}) {
        fic::DecodeOptions options;
        options.scale = scale;
        const fic::DecodeResult d = fic::decode(encoded.encoded, options);
        EXPECT_EQ(d.image.width, int(std::lround(256 * scale))) << "scale " << scale;
        EXPECT_EQ(d.image.height, int(std::lround(256 * scale))) << "scale " << scale;
    }
    fic::DecodeOptions byWidth;
    byWidth.width = 300;
    EXPECT_EQ(fic::decode(encoded.encoded, byWidth).image.height, 300);
    fic::DecodeOptions tooLarge;
    tooLarge.scale = 1000.0;
    EXPECT_THROW(fic::decode(encoded.encoded, tooLarge), engine::Error);
}

// The 2x decode of a 256x256 encode against the 512x512 original, beside bilinear
// magnification of the 1x decode (docs/fic.md, "Resolution independence").
TEST(FicDecoder, TwiceSizeDecodeAgainstBilinearMagnification) {
    const engine::Image original = fic_test::loadImage("camera_512.png");
    const fic::EncodeResult encoded = fic_test::encodeWithTolerance(fic_test::loadImage("camera_256.png"), 4.0);
    fic::DecodeOptions twice;
    twice.scale = 2.0;
    const double fractal = psnrAgainst(original, fic::decode(encoded.encoded, twice).image);
    const double bilinear = psnrAgainst(original, bilinearUpscale(fic::decode(encoded.encoded).image, 2));
    std::cout << "2x fractal decode " << fractal << " dB, bilinear 2x of the 1x decode " << bilinear << " dB\n";
    EXPECT_GT(fractal, bilinear);
}

TEST(FicColour, CodesYCbCrWithSubsampledChroma) {
    const engine::Image colour = fic_test::colourImage("astronaut_256.png");
    const fic::EncodeResult encoded = fic_test::encodeWithTolerance(colour, 6.0);
    ASSERT_EQ(encoded.encoded.colour, fic::ColourModel::YCbCr420);
    ASSERT_EQ(encoded.encoded.planes.size(), 3u);
    EXPECT_EQ(encoded.encoded.planes[1].width, 128);
    const fic::DecodeResult decoded = fic::decode(fic::parse(encoded.bytes));
    ASSERT_EQ(decoded.image.channels, 3);
    // Blue is the negative of red here, so chroma is strong and its halved resolution shows.
    EXPECT_GT(psnrAgainst(colour, decoded.image), 24.0);
    EXPECT_NEAR(psnrAgainst(colour, decoded.image), encoded.psnr, 0.1);
}

TEST(FicArithmeticCoder, RoundTripsAdaptiveAndUniformSymbols) {
    std::mt19937 random(3);
    std::vector<int> symbols;
    std::vector<std::uint32_t> uniform, counts;
    fic::ArithmeticEncoder encoder;
    fic::AdaptiveModel model(40);
    for (int i = 0; i < 20000; ++i) {
        // Skewed symbols, so the model has something to learn.
        const int s = std::min(39, int(std::geometric_distribution<int>(0.3)(random)));
        const std::uint32_t count = 1 + random() % (i % 2 ? 70000u : 300u);
        const std::uint32_t u = random() % count;
        encoder.encode(model, s);
        encoder.encodeUniform(u, count);
        symbols.push_back(s), uniform.push_back(u), counts.push_back(count);
    }
    const std::vector<std::uint8_t> bytes = encoder.finish();
    fic::ArithmeticDecoder decoder(bytes.data(), bytes.size());
    fic::AdaptiveModel decodingModel(40);
    for (std::size_t i = 0; i < symbols.size(); ++i) {
        ASSERT_EQ(decoder.decode(decodingModel), symbols[i]) << i;
        ASSERT_EQ(decoder.decodeUniform(counts[i]), uniform[i]) << i;
    }
    EXPECT_LE(decoder.bitsPastEnd(), 32u);
}

}  // namespace
