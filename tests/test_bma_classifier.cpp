#include "facade/bma_classifier.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>

#include "facade/errors.h"
#include "facade/synthetic_scene.h"
#include "test_support.h"

namespace facade {
namespace {

SyntheticScene smallScene(unsigned seed)
{
  SyntheticSceneGenerator::Options options;
  options.width = 160;
  options.height = 100;
  options.seed = seed;
  return SyntheticSceneGenerator(options).generate();
}

BmaTrainingFrame trainingFrame(const SyntheticScene& scene)
{
  return BmaTrainingFrame{scene.left, scene.disparity, scene.building, "synthetic", std::nullopt};
}

BmaClassifier::Options smallOptions()
{
  BmaClassifier::Options options;
  options.working_width_px = 160;
  options.weak_count = 20;
  options.samples_per_frame = 400;
  options.trainer = BmaClassifier::Trainer::OpenCv;  // compared with OpenCV's own prediction below
  return options;
}

/// One classifier for the whole file, trained by OpenCV: training is the slow part.
const BmaClassifier& trainedClassifier()
{
  static const BmaClassifier classifier = [] {
    std::vector<BmaTrainingFrame> frames;
    for (unsigned seed : {11u, 12u, 13u, 14u})
      frames.push_back(trainingFrame(smallScene(seed)));
    return BmaClassifier::train(frames, smallOptions());
  }();
  return classifier;
}

TEST(BmaClassifier, ConsistentPixelsOnAHandMadeHierarchy)
{
  // 4×2 pixels; level 1 pairs them along the rows, level 2 joins the pairs of each row.
  //   labels:  B B B .      level 1: a0 a0 a1 a1    level 2: A0 A0 A0 A0
  //            . . . .               a2 a2 a3 a3             A1 A1 A1 A1
  AggregateHierarchy h;
  h.width = 4;
  h.height = 2;
  h.levels.resize(2);
  h.levels[0].node_of_pixel = (cv::Mat_<int>(2, 4) << 0, 0, 1, 1, 2, 2, 3, 3);
  h.levels[0].mass = {2, 2, 2, 2};
  h.levels[1].node_of_pixel = (cv::Mat_<int>(2, 4) << 0, 0, 0, 0, 1, 1, 1, 1);
  h.levels[1].mass = {4, 4};
  const cv::Mat building = (cv::Mat_<std::uint8_t>(2, 4) << 255, 255, 255, 0, 0, 0, 0, 0);

  // Literally consistent: only the bottom row (a2, a3, A1 all background).
  const cv::Mat strict = BmaClassifier::consistentPixels(h, building, 1.0);
  EXPECT_EQ(cv::countNonZero(strict.row(0)), 0);
  EXPECT_EQ(cv::countNonZero(strict.row(1)), 4);
  // At 70 %: A0 is 75 % building, so the pixels of the pure a0 are consistent; a1 is split 50/50.
  const cv::Mat relaxed = BmaClassifier::consistentPixels(h, building, 0.7);
  EXPECT_EQ(relaxed.at<std::uint8_t>(0, 0), 255);
  EXPECT_EQ(relaxed.at<std::uint8_t>(0, 1), 255);
  EXPECT_EQ(relaxed.at<std::uint8_t>(0, 2), 0);
  EXPECT_EQ(relaxed.at<std::uint8_t>(0, 3), 0);
  EXPECT_EQ(cv::countNonZero(relaxed.row(1)), 4);
  EXPECT_THROW(BmaClassifier::consistentPixels(h, cv::Mat(3, 4, CV_8UC1), 1.0), InputError);
}

/// Our tree walk on the used features against OpenCV's predict(PREDICT_SUM) on the full feature vector, to the bit,
/// at every \p step-th pixel of \p scene.
void expectOpenCvSums(const BmaClassifier& classifier, bool disparity_model, const SyntheticScene& scene, int step)
{
  const cv::Mat ours = classifier.score(scene.left, scene.disparity, disparity_model);
  BmaFrame frame = classifier.features().prepare(scene.left, scene.disparity);
  std::vector<int> pixels;
  for (int p = 0; p < scene.left.cols * scene.left.rows; p += step)
    pixels.push_back(p);
  cv::Mat full;
  classifier.features().compute(frame, classifier.columns(disparity_model), pixels, full);
  const cv::Ptr<cv::ml::Boost> boost = classifier.boost(disparity_model);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const float opencv = boost->predict(full.row(static_cast<int>(i)), cv::noArray(), cv::ml::DTrees::PREDICT_SUM);
    EXPECT_EQ(ours.ptr<float>()[pixels[i]], opencv) << "pixel " << pixels[i];
  }
}

TEST(BmaClassifier, PredictionFromTheUsedFeaturesEqualsOpenCvsOnTheFullVector)
{
  const BmaClassifier& classifier = trainedClassifier();
  for (const bool disparity_model : {true, false}) {
    expectOpenCvSums(classifier, disparity_model, smallScene(21), 37);
    // The trees split on features of the model's own set only.
    const std::vector<std::string> used = classifier.usedFeatures(disparity_model);
    EXPECT_FALSE(used.empty());
    EXPECT_LE(used.size(), 20u);
    for (const std::string& name : used) {
      const int id = classifier.features().idOf(name);
      ASSERT_GE(id, 0);
      if (!disparity_model) {
        EXPECT_FALSE(classifier.features().specs()[id].uses_disparity) << name;
      }
    }
  }
}

TEST(BmaClassifier, DeeperTreesAreWalkedAsOpenCvDoes)
{
  // Depth-2 trees take the general node walk rather than the stump layout.
  BmaClassifier::Options options = smallOptions();
  options.max_depth = 2;  // OpenCV's trainer (smallOptions)
  options.weak_count = 8;
  options.variant = BmaClassifier::Variant::Bma;
  const BmaClassifier classifier =
      BmaClassifier::train({trainingFrame(smallScene(11)), trainingFrame(smallScene(12))}, options);
  int deep = 0;
  for (const cv::ml::DTrees::Node& node : classifier.boost(false)->getNodes())
    deep += node.parent >= 0 && node.split >= 0;
  EXPECT_GT(deep, 0) << "no tree deeper than a stump";
  expectOpenCvSums(classifier, false, smallScene(21), 53);
}

TEST(BmaClassifier, SeparatesBuildingsOnAHeldOutScene)
{
  const BmaClassifier& classifier = trainedClassifier();
  const SyntheticScene scene = smallScene(22);
  const cv::Mat p = classifier.predict(scene.left, scene.disparity);
  ASSERT_EQ(p.type(), CV_32FC1);
  ASSERT_EQ(p.size(), scene.left.size());
  double lo = 0, hi = 0;
  cv::minMaxLoc(p, &lo, &hi);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  const double on_building = cv::mean(p, scene.building)[0];
  const double elsewhere = cv::mean(p, scene.building == 0)[0];
  EXPECT_GT(on_building, elsewhere + 0.3) << "P on building " << on_building << ", elsewhere " << elsewhere;
  // Thresholded at 0.5, most pixels are right.
  const cv::Mat predicted = p > 0.5f;
  const double correct = 1.0 - cv::countNonZero(predicted != scene.building) / static_cast<double>(p.total());
  EXPECT_GT(correct, 0.85);
}

TEST(BmaClassifier, FramesOfOtherWidthsAreClassifiedAtTheWorkingWidth)
{
  const BmaClassifier& classifier = trainedClassifier();
  const SyntheticScene scene = smallScene(22);
  cv::Mat big_image, big_disparity;
  cv::resize(scene.left, big_image, {320, 200}, 0, 0, cv::INTER_LINEAR);
  cv::resize(scene.disparity, big_disparity, {320, 200}, 0, 0, cv::INTER_NEAREST);
  big_disparity *= 2.0;  // twice the focal length in pixels: twice the disparity
  cv::Mat image, disparity;
  BmaClassifier::toWorkingResolution(160, big_image, big_disparity, image, disparity);
  ASSERT_EQ(image.size(), cv::Size(160, 100));
  EXPECT_NEAR(cv::mean(disparity, disparity == disparity)[0],
              cv::mean(scene.disparity, scene.disparity == scene.disparity)[0],
              0.05 * cv::mean(scene.disparity, scene.disparity == scene.disparity)[0]);
  const cv::Mat p = classifier.predict(big_image, big_disparity);
  ASSERT_EQ(p.size(), cv::Size(320, 200));
  cv::Mat building;
  cv::resize(scene.building, building, {320, 200}, 0, 0, cv::INTER_NEAREST);
  EXPECT_GT(cv::mean(p, building)[0], cv::mean(p, building == 0)[0] + 0.3);
}

TEST(BmaClassifier, SaveAndLoadGiveIdenticalProbabilities)
{
  const BmaClassifier& classifier = trainedClassifier();
  const test::TempDir dir;
  classifier.save(dir.file("model.yml"));
  const BmaClassifier loaded = BmaClassifier::load(dir.file("model.yml"));
  const SyntheticScene scene = smallScene(23);
  const cv::Mat a = classifier.predict(scene.left, scene.disparity);
  const cv::Mat b = loaded.predict(scene.left, scene.disparity);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_EQ(loaded.usedFeatures(true), classifier.usedFeatures(true));
  EXPECT_EQ(loaded.options().working_width_px, 160);
  EXPECT_EQ(loaded.features().specs().size(), classifier.features().specs().size());
}

TEST(BmaClassifier, AWrongOrCorruptModelFileIsAClearError)
{
  const test::TempDir dir;
  EXPECT_THROW(BmaClassifier::load(dir.file("missing.yml")), IoError);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.file(name)) << text;
    return dir.file(name);
  };
  EXPECT_THROW(BmaClassifier::load(write("plain.txt", "hello")), InputError);
  EXPECT_THROW(BmaClassifier::load(write("other.yml", "%YAML:1.0\n---\nformat: something-else\n")), InputError);

  trainedClassifier().save(dir.file("model.yml"));
  std::ifstream in(dir.file("model.yml"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string good = buffer.str();
  // Cut in half, a feature renamed, the version changed, a model removed: each names the file.
  for (const std::string& bad :
       {good.substr(0, good.size() / 2), std::regex_replace(good, std::regex("point\\.x"), "point.z"),
        std::regex_replace(good, std::regex("facade-bma/1"), "facade-bma/9"),
        std::regex_replace(good, std::regex("image_model:"), "other_model:")}) {
    const std::string path = write("bad.yml", bad);
    try {
      BmaClassifier::load(path);
      ADD_FAILURE() << "a corrupt model loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

/// A classifier trained by the stump trainer, with the options that real frames want: balanced classes, the image
/// model on every pixel, the image + disparity model stacked on its score.
/// P = 1 / (1 + e^(-2F)) of the F that score() gives for the image + disparity model where there is a disparity and
/// for the model of the pixels without one elsewhere: what predict() must return, to the bit.
cv::Mat pOfTheModelsScores(const BmaClassifier& classifier, const cv::Mat& image, const cv::Mat& disparity)
{
  cv::Mat f = classifier.score(image, disparity, false);
  classifier.score(image, disparity, true).copyTo(f, disparity > 0.0f);
  cv::Mat p;
  cv::exp(f * -2.0, p);
  return 1.0 / (1.0 + p);
}

BmaClassifier stackedTraining(bool context, bool image_context = false)
{
  BmaClassifier::Options options = smallOptions();
  options.trainer = BmaClassifier::Trainer::Stumps;
  options.balance_classes = true;
  options.image_model_on_all_pixels = true;
  options.stack_image_score = true;
  options.stack_context = context;
  options.image_context_model = image_context;
  std::vector<BmaTrainingFrame> frames;
  for (unsigned seed : {11u, 12u, 13u, 14u})
    frames.push_back(trainingFrame(smallScene(seed)));
  return BmaClassifier::train(frames, options);
}

const BmaClassifier& stackedClassifier()
{
  static const BmaClassifier classifier = stackedTraining(false);
  return classifier;
}

TEST(BmaClassifier, StumpTrainerAndStackingSeparateBuildingsAndRoundTrip)
{
  const BmaClassifier& classifier = stackedClassifier();
  EXPECT_FALSE(classifier.boost(true));  // no OpenCV model behind it
  const std::vector<int>& columns = classifier.columns(true);
  ASSERT_FALSE(columns.empty());
  EXPECT_EQ(columns.back(), static_cast<int>(classifier.features().specs().size()));  // the stacked score, last
  const std::vector<std::string> used = classifier.usedFeatures(true);
  EXPECT_NE(std::find(used.begin(), used.end(), "image_model.score"), used.end());
  const SyntheticScene scene = smallScene(22);
  const cv::Mat p = classifier.predict(scene.left, scene.disparity);
  EXPECT_GT(cv::mean(p, scene.building)[0], cv::mean(p, scene.building == 0)[0] + 0.3);
  const test::TempDir dir;
  classifier.save(dir.file("stacked.yml"));
  std::ifstream in(dir.file("stacked.yml"));
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("facade-bma/2"), std::string::npos);
  const BmaClassifier loaded = BmaClassifier::load(dir.file("stacked.yml"));
  EXPECT_TRUE(loaded.options().stack_image_score);
  EXPECT_EQ(loaded.options().trainer, BmaClassifier::Trainer::Stumps);
  EXPECT_EQ(cv::norm(loaded.predict(scene.left, scene.disparity), p, cv::NORM_INF), 0.0);
  // The stacked column anywhere but last, or in an unstacked model, is refused.
  const std::string moved = std::regex_replace(text.str(), std::regex("stack_image_score: 1"), "stack_image_score: 0");
  std::ofstream(dir.file("moved.yml")) << moved;
  EXPECT_THROW(BmaClassifier::load(dir.file("moved.yml")), InputError);
}

TEST(BmaClassifier, StackedContextTrainsPredictsAndRoundTrips)
{
  // The image + disparity model stacked on the image score and its context (auto-context): its columns end with the
  // 19 stacked columns in order, it separates buildings, predict() is its models' score(), every pixel or once per
  // aggregate, and the file keeps it.
  const BmaClassifier classifier = stackedTraining(true);
  const std::vector<int>& columns = classifier.columns(true);
  const int first = static_cast<int>(classifier.features().specs().size());
  ASSERT_GE(columns.size(), 19u);
  for (int k = 0; k < 19; ++k)
    EXPECT_EQ(columns[columns.size() - 19 + static_cast<std::size_t>(k)], first + k);
  bool uses_context = false;
  for (const std::string& name : classifier.usedFeatures(true))
    uses_context |= name.rfind("image_model.context.", 0) == 0;
  EXPECT_TRUE(uses_context) << "the boosting picked no context column: the test would not test them";

  SyntheticScene scene = smallScene(22);
  const cv::Mat p = classifier.predict(scene.left, scene.disparity);
  EXPECT_GT(cv::mean(p, scene.building)[0], cv::mean(p, scene.building == 0)[0] + 0.3);
  scene.disparity(cv::Rect(0, 0, scene.disparity.cols / 3, scene.disparity.rows)).setTo(0.0f);  // pixels of both
  const cv::Mat mixed = classifier.predict(scene.left, scene.disparity);
  EXPECT_EQ(cv::countNonZero(pOfTheModelsScores(classifier, scene.left, scene.disparity) != mixed), 0);
  const cv::Mat level2 = classifier.predict(scene.left, scene.disparity, std::nullopt, nullptr, 2);
  EXPECT_LT(cv::norm(level2, mixed, cv::NORM_L1) / static_cast<double>(mixed.total()), 0.1);

  const test::TempDir dir;
  classifier.save(dir.file("context.yml"));
  const BmaClassifier loaded = BmaClassifier::load(dir.file("context.yml"));
  EXPECT_TRUE(loaded.options().stack_context);
  EXPECT_EQ(loaded.columns(true), columns);
  EXPECT_EQ(cv::norm(loaded.predict(scene.left, scene.disparity), mixed, cv::NORM_INF), 0.0);
  // The context columns in a model that says it has none, or a context model without them, are refused.
  std::ifstream in(dir.file("context.yml"));
  std::stringstream text;
  text << in.rdbuf();
  std::ofstream(dir.file("no-context.yml"))
      << std::regex_replace(text.str(), std::regex("stack_context: 1"), "stack_context: 0");
  EXPECT_THROW(BmaClassifier::load(dir.file("no-context.yml")), InputError);
  stackedClassifier().save(dir.file("plain.yml"));
  std::ifstream plain_in(dir.file("plain.yml"));
  std::stringstream plain;
  plain << plain_in.rdbuf();
  ASSERT_NE(plain.str().find("stack_context: 0"), std::string::npos);
  std::ofstream(dir.file("wants-context.yml"))
      << std::regex_replace(plain.str(), std::regex("stack_context: 0"), "stack_context: 1");
  EXPECT_THROW(BmaClassifier::load(dir.file("wants-context.yml")), InputError);
  // Context needs the stacked score.
  BmaClassifier::Options options = classifier.options();
  options.stack_image_score = false;
  EXPECT_THROW(options.validate(), InputError);
}

TEST(BmaClassifier, AnImageContextModelScoresThePixelsWithoutADisparity)
{
  // With image_context_model a third model, image features and the stacked columns, scores the pixels without a
  // disparity: predict() is the disparity model's F where there is a disparity and that model's elsewhere (which
  // score(..., false) returns), and the file keeps all three.
  const BmaClassifier classifier = stackedTraining(true, true);
  const BmaClassifier without = stackedTraining(true, false);
  const std::vector<int>& columns = classifier.columns(false);
  const int first = static_cast<int>(classifier.features().specs().size());
  ASSERT_GE(columns.size(), 19u);
  EXPECT_EQ(columns[columns.size() - 19], first);
  EXPECT_EQ(without.columns(false).back() < first, true);  // the plain image-only model has no stacked column
  // The image-only and image + disparity models are the same with or without the third.
  EXPECT_EQ(classifier.usedFeatures(true), without.usedFeatures(true));

  SyntheticScene scene = smallScene(22);
  scene.disparity(cv::Rect(0, 0, scene.disparity.cols / 2, scene.disparity.rows)).setTo(0.0f);
  const cv::Mat p = classifier.predict(scene.left, scene.disparity);
  EXPECT_EQ(cv::countNonZero(pOfTheModelsScores(classifier, scene.left, scene.disparity) != p), 0);
  const cv::Mat valid = scene.disparity > 0.0f, invalid = ~valid;  // NaN is invalid too
  const cv::Mat differs = p != without.predict(scene.left, scene.disparity);
  EXPECT_GT(cv::countNonZero(differs & invalid), 0);
  EXPECT_EQ(cv::countNonZero(differs & valid), 0);
  EXPECT_GT(cv::mean(p, scene.building & invalid)[0], cv::mean(p, (scene.building == 0) & invalid)[0] + 0.3);

  const test::TempDir dir;
  classifier.save(dir.file("image-context.yml"));
  const BmaClassifier loaded = BmaClassifier::load(dir.file("image-context.yml"));
  EXPECT_TRUE(loaded.options().image_context_model);
  EXPECT_EQ(cv::norm(loaded.predict(scene.left, scene.disparity), p, cv::NORM_INF), 0.0);
  std::ifstream in(dir.file("image-context.yml"));
  std::stringstream text;
  text << in.rdbuf();
  ASSERT_NE(text.str().find("image_context_model:"), std::string::npos);
  std::ofstream(dir.file("no-third.yml"))
      << std::regex_replace(text.str(), std::regex("image_context_model: 1"), "image_context_model: 0");
  const BmaClassifier two = BmaClassifier::load(dir.file("no-third.yml"));  // the third model is then ignored
  EXPECT_FALSE(two.options().image_context_model);
  std::ofstream(dir.file("wants-third.yml"))
      << std::regex_replace(text.str(), std::regex("\\nimage_context_model:"), "\nother_model:");
  EXPECT_THROW(BmaClassifier::load(dir.file("wants-third.yml")), InputError);
  BmaClassifier::Options options = classifier.options();
  options.stack_context = false;
  EXPECT_THROW(options.validate(), InputError);
}

TEST(BmaClassifier, TextureFeaturesAreSavedWithTheModel)
{
  BmaClassifier::Options options = smallOptions();
  options.trainer = BmaClassifier::Trainer::Stumps;
  options.features.texture = true;
  options.features.texture_scales_px = {1.5, 4.0};
  options.image_model_on_all_pixels = true;
  const std::vector<BmaTrainingFrame> frames{trainingFrame(smallScene(11)), trainingFrame(smallScene(12))};
  const BmaClassifier classifier = BmaClassifier::train(frames, options);
  const test::TempDir dir;
  classifier.save(dir.file("texture.yml"));
  const BmaClassifier loaded = BmaClassifier::load(dir.file("texture.yml"));
  EXPECT_TRUE(loaded.options().features.texture);
  EXPECT_EQ(loaded.options().features.texture_scales_px, (std::vector<double>{1.5, 4.0}));
  EXPECT_GE(loaded.features().idOf("int.L2.texture.s1.5.coherence"), 0);
  const SyntheticScene scene = smallScene(23);
  EXPECT_EQ(cv::norm(loaded.predict(scene.left, scene.disparity), classifier.predict(scene.left, scene.disparity),
                     cv::NORM_INF),
            0.0);
  // A model file from before the texture features (no texture keys) loads without them.
  trainedClassifier().save(dir.file("plain.yml"));
  std::ifstream in(dir.file("plain.yml"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string old = std::regex_replace(text.str(), std::regex("\\n *texture(_scales_px)?:[^\\n]*"), "");
  ASSERT_EQ(old.find("texture"), std::string::npos);
  std::ofstream(dir.file("old.yml")) << old;
  EXPECT_FALSE(BmaClassifier::load(dir.file("old.yml")).options().features.texture);
}

TEST(BmaClassifier, StumpModelsSumAsTheirStumpsDo)
{
  // Prediction sums a stump model as step functions per feature, those of per-aggregate features once per aggregate
  // (both hierarchies, every level); the reference is each stump of the saved model, one after the other, over the
  // full sample vector at each pixel.
  BmaClassifier::Options options = smallOptions();
  options.trainer = BmaClassifier::Trainer::Stumps;
  options.weak_count = 60;
  options.image_model_on_all_pixels = true;
  const std::vector<BmaTrainingFrame> frames{trainingFrame(smallScene(11)), trainingFrame(smallScene(12))};
  const BmaClassifier classifier = BmaClassifier::train(frames, options);
  const test::TempDir dir;
  classifier.save(dir.file("stumps.yml"));
  cv::FileStorage fs(dir.file("stumps.yml"), cv::FileStorage::READ);
  const SyntheticScene scene = smallScene(23);
  BmaFrame frame = classifier.features().prepare(scene.left, scene.disparity);
  for (const bool disparity_model : {true, false}) {
    const cv::FileNode stumps = fs[disparity_model ? "disparity_model" : "image_model"]["stumps"];
    std::vector<int> column;
    std::vector<double> threshold, left, right;
    stumps["column"] >> column;
    stumps["threshold"] >> threshold;
    stumps["left"] >> left;
    stumps["right"] >> right;
    ASSERT_EQ(column.size(), 60u);
    const cv::Mat ours = classifier.score(scene.left, scene.disparity, disparity_model);
    std::vector<int> pixels;
    for (int p = 0; p < scene.left.cols * scene.left.rows; p += 7)
      pixels.push_back(p);
    cv::Mat full;
    classifier.features().compute(frame, classifier.columns(disparity_model), pixels, full);
    for (std::size_t i = 0; i < pixels.size(); ++i) {
      double f = 0.0;
      for (std::size_t k = 0; k < column.size(); ++k)
        f += column[k] < 0 || full.at<float>(static_cast<int>(i), column[k]) <= static_cast<float>(threshold[k])
                 ? left[k]
                 : right[k];
      EXPECT_NEAR(ours.ptr<float>()[pixels[i]], f, 1e-5 * (1.0 + std::abs(f))) << "pixel " << pixels[i];
    }
  }
}

TEST(BmaClassifier, AStackedPredictionIsItsModelsScores)
{
  // predict() computes the per-pixel features both models use once (for the image-only model, on every pixel) and
  // hands their values to the image + disparity model; score() computes each model's on its own. P must be the
  // same bits: 1 / (1 + e^(-2F)) of the disparity model's F where there is a disparity, the image-only model's
  // elsewhere. The shipped gray model (stacked; its models share patch features) on a frame at its working width.
  const BmaClassifier classifier = BmaClassifier::load(std::string(FACADE_SOURCE_DIR) + "/data/bma_default.yml");
  ASSERT_TRUE(classifier.options().stack_image_score);
  std::vector<std::string> shared;
  const std::vector<std::string> image = classifier.usedFeatures(false);
  for (const std::string& name : classifier.usedFeatures(true))
    if (name.rfind("patch.", 0) == 0 && std::find(image.begin(), image.end(), name) != image.end())
      shared.push_back(name);
  ASSERT_FALSE(shared.empty()) << "no per-pixel feature used by both models: the test would not test the sharing";
  SyntheticSceneGenerator::Options o;
  o.width = classifier.options().working_width_px;
  o.height = 312;
  o.seed = 24;
  SyntheticScene scene = SyntheticSceneGenerator(o).generate();
  scene.disparity(cv::Rect(0, 0, scene.disparity.cols / 3, scene.disparity.rows)).setTo(0.0f);  // pixels of both
  const cv::Mat p = classifier.predict(scene.left, scene.disparity);
  EXPECT_EQ(cv::countNonZero(pOfTheModelsScores(classifier, scene.left, scene.disparity) != p), 0);
}

TEST(BmaClassifier, ScoreAggregateLevelMakesPConstantOverEachAggregate)
{
  BmaClassifier::Options options = smallOptions();
  options.trainer = BmaClassifier::Trainer::Stumps;
  options.score_aggregate_level = 2;
  options.image_model_on_all_pixels = true;  // these small frames have no building pixel without a disparity
  const std::vector<BmaTrainingFrame> frames{trainingFrame(smallScene(11)), trainingFrame(smallScene(12))};
  const BmaClassifier classifier = BmaClassifier::train(frames, options);
  const SyntheticScene scene = smallScene(22);
  const cv::Mat p = classifier.predict(scene.left, scene.disparity);  // at the working width: no resize
  const BmaFrame frame = classifier.features().prepare(scene.left, scene.disparity);
  const AggregateLevel& level = frame.intensityHierarchy().levels[1];
  std::vector<float> value(static_cast<std::size_t>(level.size()), -1.0f);
  int differing = 0;
  for (int v = 0; v < p.rows; ++v)
    for (int u = 0; u < p.cols; ++u) {
      float& seen = value[static_cast<std::size_t>(level.node_of_pixel.at<int>(v, u))];
      if (seen < 0.0f)
        seen = p.at<float>(v, u);
      differing += seen != p.at<float>(v, u);
    }
  EXPECT_EQ(differing, 0);
  // P still separates the classes, and the level is part of the model.
  EXPECT_GT(cv::mean(p, scene.building)[0], cv::mean(p, scene.building == 0)[0] + 0.3);
  const test::TempDir dir;
  classifier.save(dir.file("level.yml"));
  const BmaClassifier loaded = BmaClassifier::load(dir.file("level.yml"));
  EXPECT_EQ(loaded.options().score_aggregate_level, 2);
  EXPECT_EQ(cv::norm(loaded.predict(scene.left, scene.disparity), p, cv::NORM_INF), 0.0);
  options.score_aggregate_level = options.features.intensity_aggregation.levels + 1;
  EXPECT_THROW(options.validate(), InputError);
}

TEST(BmaClassifier, RepresentativeScoringTakesEachAggregatesCentralPixel)
{
  // The stacked BMA+D of the shipped recipe's shape, scored once per level-2 intensity aggregate: P is constant over
  // each aggregate and equals, at the aggregate's member nearest its centroid, the P of scoring every pixel.
  BmaClassifier::Options options = smallOptions();
  options.trainer = BmaClassifier::Trainer::Stumps;
  options.image_model_on_all_pixels = true;  // these small frames have no building pixel without a disparity
  options.stack_image_score = true;
  const std::vector<BmaTrainingFrame> frames{trainingFrame(smallScene(11)), trainingFrame(smallScene(12)),
                                             trainingFrame(smallScene(13))};
  const BmaClassifier classifier = BmaClassifier::train(frames, options);
  const SyntheticScene scene = smallScene(22);
  const cv::Mat every = classifier.predict(scene.left, scene.disparity);  // at the working width: no resize
  const cv::Mat central = classifier.predict(scene.left, scene.disparity, std::nullopt, nullptr, 2);
  const BmaFrame frame = classifier.features().prepare(scene.left, scene.disparity);
  const AggregateLevel& level = frame.intensityHierarchy().levels[1];
  std::vector<double> best(static_cast<std::size_t>(level.size()), 1e300);
  std::vector<cv::Point> nearest(best.size());
  std::vector<float> value(best.size(), -1.0f);
  int differing = 0;
  for (int v = 0; v < central.rows; ++v)
    for (int u = 0; u < central.cols; ++u) {
      const auto a = static_cast<std::size_t>(level.node_of_pixel.at<int>(v, u));
      const double d2 = (u - level.x[a]) * (u - level.x[a]) + (v - level.y[a]) * (v - level.y[a]);
      if (d2 < best[a])
        best[a] = d2, nearest[a] = cv::Point(u, v);
      if (value[a] < 0.0f)
        value[a] = central.at<float>(v, u);
      differing += value[a] != central.at<float>(v, u);
    }
  EXPECT_EQ(differing, 0);
  for (std::size_t a = 0; a < nearest.size(); ++a)
    ASSERT_EQ(central.at<float>(nearest[a]), every.at<float>(nearest[a])) << "aggregate " << a;
  EXPECT_GT(cv::mean(central, scene.building)[0], cv::mean(central, scene.building == 0)[0] + 0.3);
  EXPECT_EQ(cv::norm(classifier.predict(scene.left, scene.disparity, std::nullopt, nullptr, 0), every, cv::NORM_INF),
            0.0);
  EXPECT_THROW(classifier.predict(scene.left, scene.disparity, std::nullopt, nullptr, -1), InputError);
}

TEST(BmaClassifier, BalancedSamplingTakesHalfOfEachClass)
{
  BmaClassifier::Options options = smallOptions();
  options.trainer = BmaClassifier::Trainer::Stumps;
  options.weak_count = 2;
  options.samples_per_frame = 200;
  options.image_model_on_all_pixels = true;  // these small frames have no building pixel without a disparity
  const std::vector<BmaTrainingFrame> frames{trainingFrame(smallScene(11)), trainingFrame(smallScene(12))};
  BmaTrainingStats stats;
  options.balance_classes = true;
  BmaClassifier::train(frames, options, &stats);
  EXPECT_EQ(stats.building_samples_disparity, stats.samples_disparity / 2);
  options.balance_classes = false;
  BmaClassifier::train(frames, options, &stats);
  EXPECT_NE(stats.building_samples_disparity, stats.samples_disparity / 2);
  // The stump trainer has no deeper trees and no trimming.
  options.max_depth = 2;
  EXPECT_THROW(BmaClassifier::train(frames, options), InputError);
}

TEST(BmaClassifier, ASampleWeightDrawsThatManyTimesTheSamples)
{
  BmaClassifier::Options options = smallOptions();
  options.trainer = BmaClassifier::Trainer::Stumps;
  options.weak_count = 2;
  options.samples_per_frame = 100;
  options.image_model_on_all_pixels = true;
  std::vector<BmaTrainingFrame> frames{trainingFrame(smallScene(11)), trainingFrame(smallScene(12))};
  BmaTrainingStats plain, weighted;
  BmaClassifier::train(frames, options, &plain);
  frames[1].sample_weight = 3.0;
  BmaClassifier::train(frames, options, &weighted);
  EXPECT_EQ(plain.samples_disparity, 200);
  EXPECT_EQ(weighted.samples_disparity, 100 + 300);
  EXPECT_EQ(weighted.samples_image, 100 + 300);
  frames[1].sample_weight = 0.0;
  EXPECT_THROW(BmaClassifier::train(frames, options), InputError);
}

/// A stereo frame and a labelled image without a disparity, with small stump options that train the image-only
/// model on all pixels: what the tests of the training copies (mirror images, tones) start from.
struct ImageOnlyTraining
{
  BmaClassifier::Options options = smallOptions();
  BmaTrainingFrame stereo = trainingFrame(smallScene(11));
  BmaTrainingFrame image_only = trainingFrame(smallScene(12));

  ImageOnlyTraining()
  {
    options.trainer = BmaClassifier::Trainer::Stumps;
    options.weak_count = 5;
    options.samples_per_frame = 200;
    options.image_model_on_all_pixels = true;
    image_only.disparity_px = cv::Mat(image_only.image.size(), CV_32FC1, cv::Scalar(std::nanf("")));
  }
};

/// \p frame's mirror image (image and labels flipped left-right) in fresh buffers, as a copy added by hand.
BmaTrainingFrame mirrored(const BmaTrainingFrame& frame)
{
  BmaTrainingFrame out = frame;
  out.image = cv::Mat();  // fresh buffers: the copy's share frame's pixels
  out.building = cv::Mat();
  cv::flip(frame.image, out.image, 1);
  cv::flip(frame.building, out.building, 1);
  return out;
}

TEST(BmaClassifier, FramesWithoutADisparityAreAlsoTrainedMirrored)
{
  // mirror_image_frames: the labelled image without a disparity is trained on as itself and as its mirror image,
  // the stereo frame as itself only; without stacking that is the same training as the mirror added by hand.
  const ImageOnlyTraining t;
  const BmaClassifier::Options& options = t.options;
  const BmaTrainingFrame& stereo = t.stereo;
  const BmaTrainingFrame& image_only = t.image_only;
  const BmaTrainingFrame by_hand = mirrored(image_only);
  const cv::Mat image_before = image_only.image.clone(), building_before = image_only.building.clone();

  BmaClassifier::Options mirroring = options;
  mirroring.mirror_image_frames = true;
  BmaTrainingStats stats, hand_stats;
  const BmaClassifier mirrored = BmaClassifier::train({stereo, image_only}, mirroring, &stats);
  const BmaClassifier added = BmaClassifier::train({stereo, image_only, by_hand}, options, &hand_stats);
  EXPECT_EQ(cv::norm(image_only.image, image_before, cv::NORM_INF), 0.0);  // the given frames stay as they were
  EXPECT_EQ(cv::norm(image_only.building, building_before, cv::NORM_INF), 0.0);
  EXPECT_EQ(stats.frames, 3);
  EXPECT_EQ(stats.samples_image, hand_stats.samples_image);
  EXPECT_EQ(stats.samples_disparity, 200);  // the stereo frame's, once
  const SyntheticScene scene = smallScene(22);
  const cv::Mat p = mirrored.predict(scene.left, scene.disparity);
  EXPECT_EQ(cv::norm(p, added.predict(scene.left, scene.disparity), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(p, BmaClassifier::train({stereo, image_only}, options).predict(scene.left, scene.disparity),
                     cv::NORM_INF),
            0.0);

  const test::TempDir dir;
  mirrored.save(dir.file("mirrored.yml"));
  added.save(dir.file("added.yml"));
  EXPECT_TRUE(BmaClassifier::load(dir.file("mirrored.yml")).options().mirror_image_frames);
  EXPECT_FALSE(BmaClassifier::load(dir.file("added.yml")).options().mirror_image_frames);
}

TEST(BmaClassifier, FramesWithoutADisparityAreAlsoTrainedThroughAnotherTone)
{
  // vary_tone_frames: the labelled image without a disparity is also trained on through the brighter tone curve
  // (gray: 255 (I / 255)^0.6), its mirror image through the darker one (^1.6), the stereo frame as itself only;
  // without stacking that is the same training as those copies added by hand.
  const ImageOnlyTraining t;
  const BmaClassifier::Options& options = t.options;
  const BmaTrainingFrame& stereo = t.stereo;
  const BmaTrainingFrame& image_only = t.image_only;
  // A tone curve is per pixel, so the mirror's darker copy is the mirror image toned.
  const auto tone = [](const BmaTrainingFrame& frame, double gamma) {
    BmaTrainingFrame out = frame;
    out.image = cv::Mat(frame.image.size(), CV_8UC1);
    out.building = frame.building.clone();
    for (int v = 0; v < frame.image.rows; ++v)
      for (int u = 0; u < frame.image.cols; ++u)
        out.image.at<std::uint8_t>(v, u) =
            cv::saturate_cast<std::uint8_t>(255.0 * std::pow(frame.image.at<std::uint8_t>(v, u) / 255.0, gamma));
    return out;
  };
  const BmaTrainingFrame mirror = mirrored(image_only);
  const cv::Mat image_before = image_only.image.clone();

  BmaClassifier::Options toning = options;
  toning.vary_tone_frames = true;
  BmaTrainingStats stats, hand_stats;
  const BmaClassifier toned = BmaClassifier::train({stereo, image_only}, toning, &stats);
  const BmaClassifier added = BmaClassifier::train({stereo, image_only, tone(image_only, 0.6)}, options, &hand_stats);
  EXPECT_EQ(cv::norm(image_only.image, image_before, cv::NORM_INF), 0.0);  // the given frame stays as it was
  EXPECT_EQ(stats.frames, 3);
  EXPECT_EQ(stats.samples_image, hand_stats.samples_image);
  EXPECT_EQ(stats.samples_disparity, 200);  // the stereo frame's, once
  const SyntheticScene scene = smallScene(22);
  const cv::Mat p = toned.predict(scene.left, scene.disparity);
  EXPECT_EQ(cv::norm(p, added.predict(scene.left, scene.disparity), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(p, BmaClassifier::train({stereo, image_only}, options).predict(scene.left, scene.disparity),
                     cv::NORM_INF),
            0.0);

  // With mirroring: the frame, its brighter copy, its mirror image, the mirror's darker copy.
  toning.mirror_image_frames = true;
  const BmaClassifier both = BmaClassifier::train({stereo, image_only}, toning, &stats);
  EXPECT_EQ(stats.frames, 5);
  const BmaClassifier both_by_hand =
      BmaClassifier::train({stereo, image_only, tone(image_only, 0.6), mirror, tone(mirror, 1.6)}, options);
  EXPECT_EQ(cv::norm(both.predict(scene.left, scene.disparity), both_by_hand.predict(scene.left, scene.disparity),
                     cv::NORM_INF),
            0.0);

  const test::TempDir dir;
  toned.save(dir.file("toned.yml"));
  EXPECT_TRUE(BmaClassifier::load(dir.file("toned.yml")).options().vary_tone_frames);
  added.save(dir.file("added.yml"));
  EXPECT_FALSE(BmaClassifier::load(dir.file("added.yml")).options().vary_tone_frames);
}

TEST(BmaClassifier, RejectsTrainingItCannotDo)
{
  BmaClassifier::Options options = smallOptions();
  EXPECT_THROW(BmaClassifier::train({}, options), InputError);
  SyntheticScene scene = smallScene(11);
  // No building pixels at all: a model would see one class.
  BmaTrainingFrame empty{scene.left, scene.disparity, cv::Mat::zeros(scene.left.size(), CV_8UC1), "empty",
                         std::nullopt};
  EXPECT_THROW(BmaClassifier::train({empty}, options), InputError);
  BmaTrainingFrame wrong{scene.left, scene.disparity, cv::Mat::zeros(3, 3, CV_8UC1), "wrong", std::nullopt};
  EXPECT_THROW(BmaClassifier::train({wrong}, options), InputError);
  options.weak_count = 0;
  EXPECT_THROW(BmaClassifier::train({trainingFrame(scene)}, options), InputError);
  EXPECT_THROW(trainedClassifier().predict(scene.left, cv::Mat(4, 4, CV_32FC1)), InputError);
}

}  // namespace
}  // namespace facade
