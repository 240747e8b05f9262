// The multiple-shooting NLP of the lynx walking problem evaluated with one and
// with two threads: every value, derivative and Hessian entry is the same to
// the bit (the knots are evaluated in parallel and summed in a fixed order).
#include <gtest/gtest.h>

#include <iostream>
#include <random>

#include "ocelot/config.hpp"

using namespace ocelot;

namespace {

struct Evaluation {
  double f = 0.0;
  std::vector<double> grad, g, jac, hess;
};

Evaluation evaluate(TranscribedNlp& nlp, const std::vector<double>& x,
                    const std::vector<double>& lambda, int threads) {
  nlp.setEvaluationThreads(threads);
  const NlpStructure& s = nlp.structure();
  Evaluation e;
  e.grad.resize(s.num_variables);
  e.g.resize(s.num_constraints);
  e.jac.resize(s.jac_rows.size());
  e.hess.resize(s.hess_rows.size());
  EXPECT_TRUE(nlp.objective(x.data(), e.f)) << nlp.lastError();
  EXPECT_TRUE(nlp.gradient(x.data(), e.grad.data())) << nlp.lastError();
  EXPECT_TRUE(nlp.constraints(x.data(), e.g.data())) << nlp.lastError();
  EXPECT_TRUE(nlp.jacobian(x.data(), e.jac.data())) << nlp.lastError();
  EXPECT_TRUE(nlp.hessian(x.data(), 0.7, lambda.data(), e.hess.data())) << nlp.lastError();
  return e;
}

}  // namespace

TEST(ParallelEvaluation, LynxWalkingNlpIsTheSameOnOneAndTwoThreads) {
  PluginRegistry registry;
  registry.loadAll();
  Config c = loadConfig(std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/walking.yaml");
  ocelot::Setup s = buildSetup(c, registry);
  auto nlp = s.transcription->transcribe(s.problem);
  const NlpStructure& st = nlp->structure();
  std::vector<double> x(st.num_variables), lambda(st.num_constraints);
  nlp->initialGuess(x.data());
  const unsigned seed = 20261220u;
  std::cout << "seed " << seed << "\n";
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (auto& v : x) v += noise(rng);
  for (auto& l : lambda) l = 100.0 * noise(rng);
  const Evaluation one = evaluate(*nlp, x, lambda, 1);
  const Evaluation two = evaluate(*nlp, x, lambda, 2);
  const Evaluation again = evaluate(*nlp, x, lambda, 1);
  EXPECT_EQ(one.f, two.f);
  EXPECT_EQ(one.grad, two.grad);
  EXPECT_EQ(one.g, two.g);
  EXPECT_EQ(one.jac, two.jac);
  EXPECT_EQ(one.hess, two.hess);
  EXPECT_EQ(one.hess, again.hess);
}
