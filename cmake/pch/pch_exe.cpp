// The precompiled headers' donor for programs (cmake/EeballPch.cmake).
int main() { return 0; }
