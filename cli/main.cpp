#include <cstdio>
int main() { std::fputs("usage: anima check|schedule|perform|realize|serve|character|lexicon ...\n", stderr); return 2; }
