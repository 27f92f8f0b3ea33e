// The program of a layer check (cmake/layers.cmake): what is checked is that it links at all.
int main() { return 0; }
