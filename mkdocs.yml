site_name: wbopt
site_description: Learning safe controllers for redundant robots with constrained black-box optimization
docs_dir: docs
site_dir: site
theme: readthedocs
strict: true
nav:
  - Home: index.md
  - Running and sweeping: running.md
  - Optimizers: optimizers.md
  - From Python: python.md
  - Extending: extending.md
  - Design: design.md
  - Results:
      - Jaco (§4.1.1-4.1.3): results/jaco.md
      - KUKA LWR (§4.1.4): results/kuka.md
      - RB1 and RB2 (§3.8.1): results/rb.md
      - iCub reaching (§4.2): results/icub_reach.md
  - Stand-up (§4.3): standup.md
  - iCub model: icub.md
  - Performance: performance.md
  - Safety: safety.md
  - Verify: verify.md
  - Determinism: determinism.md
  - Tests: tests.md
