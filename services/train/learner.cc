#include "services/train/learner.h"

#include "services/train/bo_learner.h"
#include "services/train/run_learner.h"

namespace btrl::train {

StatusOr<std::unique_ptr<Learner>> NewLearner(const TrainOptions& options, const RunSetup& setup) {
  switch (setup.method->learner_kind()) {
    case rollout::LearnerKind::kSac: {
      BTRL_ASSIGN_OR_RETURN(RunLearnerOptions o, LearnerOptionsFor(options, setup));
      return std::unique_ptr<Learner>(new RunLearner(o));
    }
    case rollout::LearnerKind::kBayesianOptimisation: {
      BTRL_ASSIGN_OR_RETURN(BoLearnerOptions o, BoLearnerOptionsFor(options, setup));
      BTRL_ASSIGN_OR_RETURN(std::unique_ptr<BoLearner> l, BoLearner::Create(std::move(o)));
      return std::unique_ptr<Learner>(std::move(l));
    }
  }
  return InternalError("method " + std::string(setup.method->name()) + " has an unknown learner kind");
}

}  // namespace btrl::train
