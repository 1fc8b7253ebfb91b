// Copyright 2026 airpath developers. Apache-2.0.
#include <gtest/gtest.h>
