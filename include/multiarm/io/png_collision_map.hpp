#pragma once
/// @file
/// Image export of the time-adjustment collision map (planning/time_adjustment/): PNG (zlib),
/// PPM or PGM, with schedules drawn on it.

#include <string>
#include <vector>

#include "multiarm/planning/time_adjustment/collision_map.hpp"
#include "multiarm/planning/time_adjustment/time_adjustment.hpp"

namespace multiarm::io {

/// Writes the map as an image, s1 across (left to right), s2 up, one pixel per finest cell
/// scaled by @p pixels_per_cell: free white, obstacle dark, leaf borders light grey, curves in
/// red (grey in PGM). The format follows the file extension: .png (zlib), .ppm (colour) or
/// .pgm (grey). @throws multiarm::Error naming the file when it cannot be written or the
/// extension is none of these. Written whole (writeFileAtomically).
void writeCollisionMapImage(const planning::time_adjustment::CollisionMap& map, const std::string& path,
                            const std::vector<planning::time_adjustment::MapCurve>& curves = {},
                            int pixels_per_cell = 4);

/// The image bytes writeCollisionMapImage() writes (the format from @p path's extension).
std::string collisionMapImage(const planning::time_adjustment::CollisionMap& map, const std::string& path,
                              const std::vector<planning::time_adjustment::MapCurve>& curves = {},
                              int pixels_per_cell = 4);

/// The image bytes of the collision map of @p step with its chosen schedule drawn.
/// @throws multiarm::Error naming @p path when the step has no map.
std::string stepImage(const planning::time_adjustment::CoordinationStep& step, const std::string& path,
                      int pixels_per_cell = 4);

/// Writes the collision map of @p step with its chosen schedule drawn (writeCollisionMapImage).
void writeStepImage(const planning::time_adjustment::CoordinationStep& step, const std::string& path,
                    int pixels_per_cell = 4);

}  // namespace multiarm::io
