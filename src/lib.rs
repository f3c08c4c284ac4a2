pub use vesselsim_core as core;
