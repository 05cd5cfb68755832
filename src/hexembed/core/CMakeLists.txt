hexembed_module(core DEPS Eigen3::Eigen fmt::fmt TBB::tbb Threads::Threads)
