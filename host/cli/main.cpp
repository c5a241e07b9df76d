#include <iostream>

int main() {
    std::cerr << "lidar-refine: usage: lidar-refine COMMAND ...\n";
    return 2;
}
