// rmpkit_campaign: the campaigns of tests/campaigns/campaign.hpp from the command line (docs/testing.md#campaigns).
#include <iostream>

#include "campaign.hpp"

int main(int argc, char** argv) {
  return rmpkit::campaign::campaignMain(std::vector<std::string>(argv + 1, argv + argc), argv[0], std::cout, std::cerr);
}
