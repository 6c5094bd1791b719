// The vision trackers' plugin library: its descriptor and component list.
#include "contour.hpp"
#include "lucas_kanade.hpp"
#include "markers.hpp"

#include <softservo/plugin.hpp>

SOFTSERVO_PLUGIN(softservo_trackers,
                 softservo::describe<softservo::trackers::LucasKanadeTracker>(
                     "lucas_kanade", "1.0.0",
                     "pyramidal Lucas-Kanade point tracker with forward-backward, appearance and border checks",
                     softservo::trackers::LucasKanadeTracker::params()),
                 softservo::describe<softservo::trackers::MarkerTracker>(
                     "markers", "1.0.0",
                     "dark/bright/coloured dot detector keeping identities by prediction and assignment",
                     softservo::trackers::MarkerTracker::params()),
                 softservo::describe<softservo::trackers::ContourTracker>(
                     "contour", "1.0.0",
                     "N ordered points on an object's outline (or centre line) segmented from a plain backdrop",
                     softservo::trackers::ContourTracker::params(), {"outline"}))
