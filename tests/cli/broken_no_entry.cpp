// A shared library that is not an ipbench plugin: it lacks the entry point.
extern "C" int not_an_ipbench_plugin() { return 42; }
