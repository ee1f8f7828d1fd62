bubbles_library(bubbles_core SOURCES error.cpp state_archive.cpp DEPS TBB::tbb)
