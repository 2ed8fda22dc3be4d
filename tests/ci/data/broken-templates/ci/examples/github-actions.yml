# A broken template for tests/ci/check-ci-templates: it runs a script the repository lacks.
name: broken
on: push
jobs:
  test:
    runs-on: ubuntu-latest
    steps:
      - run: ci/no-such-script --flag
