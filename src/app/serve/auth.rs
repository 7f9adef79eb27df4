//! The server's token, as Jupyter does it: bound to anything but loopback, every page and API call
//! needs it (an `Authorization: Bearer` header, a `token` query value, or the cookie that opening
//! the page's URL with `?token=` sets), compared in constant time so that its bytes cannot be
//! guessed one at a time from response times.

use subtle::ConstantTimeEq as _;

/// The cookie that carries the token after the page was opened with it, for the server on
/// `port`: each port a cookie of its own, since a browser sends a host's cookies to all its ports
/// (one server's page would otherwise overwrite, and so log out, another's).
pub fn cookie_name(port: u16) -> String {
    format!("synseek_token_{port}")
}

/// The token from the environment variable of this name, if `--token` is not given: a token on
/// the command line is visible to every user of the machine (`ps`).
pub const TOKEN_VARIABLE: &str = "SYNSEEK_TOKEN";

/// A fresh token: 24 random bytes from the operating system, as 48 hex digits.
pub fn generate() -> anyhow::Result<String> {
    let mut bytes = [0u8; 24];
    getrandom::fill(&mut bytes).map_err(|e| anyhow::anyhow!("cannot draw a random token: {e}"))?;
    Ok(bytes.iter().map(|b| format!("{b:02x}")).collect())
}

/// Refuses a token that is too short to guard a server or that a URL or header cannot carry.
pub fn check_token(token: &str) -> Result<(), crate::error::InputError> {
    if token.len() < 16 || !token.bytes().all(|b| b.is_ascii_alphanumeric() || b"-._~".contains(&b)) {
        return Err(crate::error::InputError::new("--token", "must have at least 16 characters, each a letter, a digit or one of - . _ ~ (so that a URL carries it as it is)"));
    }
    Ok(())
}

/// What a request presents: its `Authorization` header, its query and its `Cookie` header.
#[derive(Debug, Clone, Copy, Default)]
pub struct Presented<'a> {
    /// The `Authorization` header's value.
    pub authorization: Option<&'a str>,
    /// The query string (after `?`).
    pub query: Option<&'a str>,
    /// The `Cookie` header's value.
    pub cookie: Option<&'a str>,
}

/// The token the request presents in its query, if any.
pub fn query_token(query: Option<&str>) -> Option<&str> {
    query?.split('&').find_map(|kv| kv.strip_prefix("token="))
}

/// Whether `given` is `token`, compared in constant time.
pub fn same(token: &str, given: &str) -> bool {
    bool::from(given.as_bytes().ct_eq(token.as_bytes()))
}

/// The credentials of an `Authorization: Bearer TOKEN` header (the scheme in any case, as
/// RFC 7235 has it).
fn bearer(header: &str) -> Option<&str> {
    let (scheme, rest) = header.trim().split_once(char::is_whitespace)?;
    scheme.eq_ignore_ascii_case("bearer").then(|| rest.trim())
}

/// Whether the request presents `token` in any of the three places (the cookie named `cookie`).
pub fn allows(token: &str, cookie: &str, presented: &Presented) -> bool {
    let header = presented.authorization.and_then(bearer);
    let from_cookie = presented.cookie.and_then(|c| c.split(';').map(str::trim).find_map(|kv| kv.strip_prefix(cookie).and_then(|v| v.strip_prefix('='))));
    // Every place is compared (no early return), so the time does not say which one matched.
    let found = [header, query_token(presented.query), from_cookie].into_iter().flatten().fold(false, |any, given| same(token, given) | any);
    found
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_token_is_taken_from_the_header_the_query_or_the_cookie_and_nothing_else() {
        let t = generate().unwrap();
        assert_eq!(t.len(), 48);
        assert_ne!(t, generate().unwrap());
        let name = cookie_name(9090);
        let auth = format!("Bearer {t}");
        let lower = format!("bearer {t}");
        let query = format!("a=1&token={t}");
        let cookie = format!("x=1; {name}={t}");
        assert!(allows(&t, &name, &Presented { authorization: Some(&auth), ..Default::default() }));
        assert!(allows(&t, &name, &Presented { authorization: Some(&lower), ..Default::default() }), "the scheme in lower case");
        assert!(allows(&t, &name, &Presented { query: Some(&query), ..Default::default() }));
        assert!(allows(&t, &name, &Presented { cookie: Some(&cookie), ..Default::default() }));
        assert!(!allows(&t, &cookie_name(9091), &Presented { cookie: Some(&cookie), ..Default::default() }), "another port's cookie");
        assert!(!allows(&t, &name, &Presented::default()));
        // The same but for its last digit (a token that ends in 0 gets a 1).
        let almost = format!("{}{}", &t[..47], if t.ends_with('0') { '1' } else { '0' });
        let wrong = format!("Bearer {almost}");
        assert!(!allows(&t, &name, &Presented { authorization: Some(&wrong), query: Some("token="), cookie: Some("synseek_token_x=1") }));
        assert!(!allows(&t, &name, &Presented { authorization: Some(&t), ..Default::default() }), "without `Bearer `");
    }

    #[test]
    fn a_short_or_unsafe_token_is_refused() {
        assert!(check_token("0123456789abcdef").is_ok());
        assert!(check_token("short").is_err());
        assert!(check_token("0123456789abcdef&x").is_err());
    }
}
