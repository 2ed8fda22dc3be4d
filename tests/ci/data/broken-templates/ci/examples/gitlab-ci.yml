# A broken template for tests/ci/check-ci-templates: it runs a program no CMakeLists.txt builds.
job:
  script:
    - build/release/bin/no_such_program --help
