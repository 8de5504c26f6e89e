// The owner of the tests' precompiled header (tests/CMakeLists.txt): the header is the product;
// this file only gives the object library something to compile.
