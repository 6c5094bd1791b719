// softservo/identifiable.hpp — an optional second interface for components
// whose model is identified offline, before they can run: `softservo identify
// CONFIG --out FILE` (the least-squares method of the paper's Section III-A-1
// is one: b̂ of eq. 8 is fitted to testing deformations).
//
//   class MyEstimator final : public softservo::Estimator, public softservo::Identifiable {
//     double begin_identification() override;
//     std::string finish_identification(const std::string& path) override;
//   };
//
// What the host does with it, in this order:
//   1. builds the pipeline as `run` does, except that the [estimator]'s
//      Context has `identifying = true`: the parameters the identification
//      produces (a model file not written yet) may be missing, and the
//      component must construct without them;
//   2. asks that component for this interface (dynamic_cast; the type
//      information lives in the SDK library, so it works across dlopen) and
//      stops with a usage error naming the estimator when it is absent;
//   3. calls begin_identification(): from then on the component drives the
//      testing deformations itself — its exploring() stays true and writes
//      their velocity, its update() records each observation;
//   4. runs the loop (same clock, safety layer, world, camera, tracker and
//      features as `run`, no run outputs) for the duration returned;
//   5. only if the loop ran that full duration (no fault, no safety stop),
//      calls finish_identification(path) and prints the line it returns.
#pragma once

#include <string>

namespace softservo {

class Identifiable {
 public:
  virtual ~Identifiable();

  // Before reset() and the first cycle: switches to the testing
  // deformations and returns how long they must run (seconds, > 0). May
  // allocate (the sample storage) and throw Error / ConfigError.
  virtual double begin_identification() = 0;

  // After the run: fits the model to what was recorded and writes it to
  // `path`, in the form the component reads back at construction. Returns one
  // line for the user (what was fitted, how well). Throws Error with the
  // reason when the data cannot be fitted or the file cannot be written.
  virtual std::string finish_identification(const std::string& path) = 0;
};

}  // namespace softservo
