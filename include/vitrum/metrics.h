// Image metrics for comparing a render against a reference: PSNR, SSIM and absolute errors on
// 8-bit sRGB-encoded images, a diff heat map, and the geometric error of where points land.
//
// Masks are Image8 of the images' size; a pixel is in the mask when its red channel is >= 128.
#pragma once

#include "vitrum/error.h"
#include "vitrum/image.h"

#include <cstddef>
#include <optional>
#include <string>

namespace vitrum {

// Metrics of image B against image A over the RGB channels of the sRGB-encoded codes (alpha is
// ignored). Undefined values (no pixel to average over) are NaN; the apps print them as "n/a".
struct ImageMetrics {
    // 10 log10(1 / MSE) in dB, with MSE the mean over pixels and RGB channels of the squared
    // difference of codes / 255 (values in [0, 1]); +infinity when the images are equal there.
    double psnr = 0;
    double mse = 0;
    // Wang et al. 2004 on Rec. 709 luma Y' = 0.2126 R' + 0.7152 G' + 0.0722 B' of the
    // sRGB-encoded values in [0, 1] (not linear luminance): 11 x 11 Gaussian window of
    // sigma 1.5 px, K1 = 0.01, K2 = 0.03, L = 1, averaged over the ssimPixels window centres
    // whose whole window lies inside the image (and inside the mask, when there is one).
    double ssim = 0;
    // Mean and maximum over pixels and RGB channels of |A - B|, in 8-bit codes (0 to 255).
    double meanAbsError = 0;
    double maxAbsError = 0;
    size_t pixels = 0;     // pixels PSNR, MSE and the absolute errors are taken over
    size_t ssimPixels = 0; // window centres SSIM is averaged over
};

// What the compared images are called in error messages (usually their file names).
struct ImageNames {
    std::string a = "image A";
    std::string b = "image B";
    std::string mask = "mask";
};

// Fails, naming the images and both sizes, when B or the mask (if any) is not the size of A:
// compareImages' check, for sizes read before the images are decoded (imageSize).
Status checkImageSizes(ImageSize a, ImageSize b, const ImageSize* mask, const ImageNames& names);

// Compares B against A over the whole image or, with a mask, over the mask's pixels; SSIM then
// uses only pixels whose whole 11 x 11 window lies in the mask (the mask eroded by the window).
// Fails, naming the images and both sizes, when B or the mask is not the size of A.
Result<ImageMetrics> compareImages(const Image8& a, const Image8& b, const Image8* mask = nullptr,
                                   const ImageNames& names = {});

// The largest difference that the heat map shows at full scale, in 8-bit codes: the scale is
// fixed so that heat maps of different image pairs can be compared by eye.
constexpr int kHeatMapFullScale = 64;

// Per pixel, the largest |A - B| over RGB mapped through an inferno-like colour map from black
// (equal) to pale yellow (kHeatMapFullScale codes or more, clamped). With a mask, pixels outside
// it show A as grey at 25 % brightness instead. Alpha is opaque. Fails as compareImages does.
Result<Image8> diffHeatMap(const Image8& a, const Image8& b, const Image8* mask = nullptr,
                           const ImageNames& names = {});

// How far, in pixels, the drawn image puts each world point from where the reference puts it.
// Statistics are NaN when no pixel was measured.
struct GeometricError {
    size_t measured = 0;  // drawn pixels whose point was found in the truth image
    size_t unmatched = 0; // drawn pixels whose point is not visible near them in the truth
    size_t missing = 0;   // pixels where the truth shows a point and nothing was drawn
    double mean = 0;      // pixels
    double p95 = 0;       // pixels, nearest-rank 95th percentile
    double max = 0;       // pixels
};

// The points of both images and the mask, named in error messages.
struct PointImageNames {
    std::string drawn = "drawn points";
    std::string truth = "true points";
    std::string mask = "mask";
};

// The largest searchRadius geometricError accepts, in pixels; the search costs (2r + 1)^2
// distance tests a pixel.
constexpr int kMaxSearchRadius = 64;
// A searchRadius outside 1 to kMaxSearchRadius, or none.
std::optional<SettingProblem> findSearchRadiusProblem(int searchRadius);

// For each pixel p (in the mask, when given) where `drawn` has a point X: the pixel q of `truth`
// within searchRadius of p in x and in y whose point is nearest X, refined to q + d by one
// least-squares step on truth's finite-difference Jacobian at q (d clamped to +-1 px); the
// error is |q + d - p|. A point counts as unmatched, not as an error, when the truth shows it
// nowhere near p: no truth point in the search window, no neighbour of q with a point along x
// or y, a degenerate Jacobian, the nearest truth point farther from X than 2 pixel footprints
// (the longer Jacobian column, metres a pixel), or X still farther than half a footprint from
// the refined position (the match lies off the truth's edge or across a fold). Runs on all
// hardware threads. Fails when the sizes differ or searchRadius is not 1 to kMaxSearchRadius.
Result<GeometricError> geometricError(const PointImage& drawn, const PointImage& truth,
                                      const Image8* mask, int searchRadius,
                                      const PointImageNames& names = {});

} // namespace vitrum
