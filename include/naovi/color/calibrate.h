// Automatic colour calibration (the NaoVi thesis, section 7.2): k-means over the pixels of one or
// more frames, seeded with the known field colours (adapted to the frames' exposure and saturation
// through the field green) or with a previous calibration's centroids; the clusters keep the class of
// their seed; every cell of a 64^3 table takes the class of its nearest centroid, or none when it is
// far from all; the 3x256 table is fitted to that cube, weighted by how often each cell occurs.
// docs/calibration.md explains the steps and the constants.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "naovi/color/lut.h"
#include "naovi/image.h"

namespace naovi::color {

// A seed or a centroid in YUV. cls is the 1-based class index in CalibrationOptions::classes, or 0 for
// a "none" cluster (dark, grey: colours that belong to no class).
struct Centroid {
  int cls = 0;
  float y = 0, u = 0, v = 0;
  float radius = 0;  // RMS distance of the cluster's pixels from the centroid (weighted space)
  long count = 0;    // pixels in the cluster
};

// A class's nominal colour (sRGB, as the object is painted), from which its seed is made.
struct NominalColour {
  std::string className;  // one of the classes; "" for a none seed
  Rgb rgb;
};

struct CalibrationOptions {
  std::vector<ColorClass> classes = defaultClasses2009();
  // Nominal colours of the 2009 field and of the none seeds (docs/calibration.md). The class named
  // `groundClass` must be among them: it anchors the adaptation.
  std::vector<NominalColour> nominal = nominal2009();
  std::string groundClass = "green";
  int sampleStep = 2;         // use every sampleStep-th luma sample in x and in y
  float chromaWeight = 2.0f;  // U and V count this much more than Y in distances
  // A cell whose Mahalanobis distance from its most likely cluster is above this is none (4: the
  // 99.9 % quantile of the chi distribution with 3 degrees of freedom is 4.03).
  float maxMahalanobis = 4.0f;
  float minVariance = 4.0f;  // added to each cluster's variances (YUV units squared)
  // Standard deviation of the light factor s in the shading model (a surface's colour scales as
  // s * (Y, U - 128, V - 128)): each class cluster is widened along that direction to it. Negative:
  // measured on the ground class's pixels (CalibrationResult::lightSpread); 0: no shading model.
  float lightSpread = -1.0f;
  int maxIterations = 30;
  double epsilon = 0.05;            // k-means stops when centroids move less than this
  double minGroundFraction = 0.05;  // fewer pixels in the ground class's hue sector: "no green" error
  static std::vector<NominalColour> nominal2009();
};

struct CalibrationResult {
  std::vector<Centroid> seeds;      // as used (adapted nominal or previous)
  std::vector<Centroid> centroids;  // after k-means
  CubeLut cube;
  BitLut bits;
  long pixels = 0;                 // pixels clustered
  double lightSpread = 0;          // the shading model's spread, as used
  int iterations = 0;              // k-means iterations used (cv::kmeans does not report them: the limit)
  double seconds = 0;              // wall time of calibrate()
  std::vector<std::string> notes;  // e.g. "class yellow: cluster drifted, left empty"
};

using Progress = std::function<void(double fraction, const std::string& stage)>;

// Throws std::invalid_argument for no frames, invalid views, or frames without the ground colour
// ("no green": fewer than minGroundFraction of the pixels in its hue sector).
// With `previous` non-empty, its centroids are the seeds (recalibration under changed light).
CalibrationResult calibrate(const std::vector<ImageView>& frames, const CalibrationOptions& options = {},
                            const std::vector<Centroid>& previous = {}, const Progress& progress = {});

// The centroids as LUT file lines ("centroid <class|none> y u v radius count") and back; saved in the
// LUT file after the classes (docs/lut-format.md) so that a later run can start from them.
std::string formatCentroids(const std::vector<Centroid>& c, const std::vector<ColorClass>& classes);
// Reads the "centroid" lines of a LUT file; throws LutError naming file, line and field.
std::vector<Centroid> loadCentroids(const std::string& lutPath, const std::vector<ColorClass>& classes);

// Per-class agreement of two classifiers on the same frames: for each class c of `reference`,
// agree[c] = pixels both give class c (matched by name), refCount[c] = pixels the reference gives c,
// testCount[c] = pixels the tested one gives c. recall = agree / refCount, precision = agree / testCount.
struct Agreement {
  std::vector<std::string> names;
  std::vector<long> agree, refCount, testCount;
  double recall(int i) const { return refCount[i] ? static_cast<double>(agree[i]) / refCount[i] : 0.0; }
  double precision(int i) const { return testCount[i] ? static_cast<double>(agree[i]) / testCount[i] : 0.0; }
  int find(const std::string& name) const;
};
void accumulateAgreement(const Classifier& reference, const Classifier& tested, const ImageView& frame,
                         Agreement& into);

}  // namespace naovi::color
