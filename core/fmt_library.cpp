// fmt's compiled part, built once here for all of mars. fmt used header-only compiles its
// formatting core again in every file (about 40% of each file's compile time); Debian ships
// no static libfmt for the static mars binary. So the headers are used in the library mode
// and this file provides what they declare extern: the functions of fmt/format-inl.h and
// the template instances fmt/format.h names with `extern template` or FMT_API.
#include <fmt/format-inl.h>

#include <locale>

FMT_BEGIN_NAMESPACE
namespace detail {

template auto dragonbox::to_decimal(float x) noexcept -> dragonbox::decimal_fp<float>;
template auto dragonbox::to_decimal(double x) noexcept -> dragonbox::decimal_fp<double>;
template locale_ref::locale_ref(const std::locale& loc);
template auto locale_ref::get<std::locale>() const -> std::locale;
template auto thousands_sep_impl(locale_ref) -> thousands_sep_result<char>;
template auto decimal_point_impl(locale_ref) -> char;

}  // namespace detail
FMT_END_NAMESPACE
