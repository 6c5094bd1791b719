#include "estimators/matrix_param.hpp"

#include <string>

namespace softservo::estimators {

Matrix matrix_from_rows(const Rows& rows, int expected_rows, int expected_cols, const std::string& key) {
  auto shape = [&] { return std::to_string(expected_rows) + "×" + std::to_string(expected_cols); };
  if (static_cast<int>(rows.size()) != expected_rows)
    throw ConfigError(key, key + " must be " + shape() + " (m feature values × n robot coordinates), got " +
                               std::to_string(rows.size()) + " rows");
  Matrix M(expected_rows, expected_cols);
  for (int i = 0; i < expected_rows; ++i) {
    if (static_cast<int>(rows[i].size()) != expected_cols)
      throw ConfigError(key, key + " must be " + shape() + ", row " + std::to_string(i) + " has " +
                                 std::to_string(rows[i].size()) + " entries");
    for (int j = 0; j < expected_cols; ++j) M(i, j) = rows[i][j];
  }
  return M;
}

}  // namespace softservo::estimators
