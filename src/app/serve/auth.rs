//! The server's token, as Jupyter does it: bound to anything but loopback, every page and API call
//! needs it (an `Authorization: Bearer` header, a `token` query value, or the cookie that opening
//! the page's URL with `?token=` sets), compared in constant time so that its bytes cannot be
//! guessed one at a time from response times.

use subtle::ConstantTimeEq as _;

/// The cookie that carries the token after the page was opened with it.
pub const COOKIE: &str = "synseek_token";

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

/// Whether the request presents `token` in any of the three places.
pub fn allows(token: &str, presented: &Presented) -> bool {
    let matches = |given: &str| bool::from(given.as_bytes().ct_eq(token.as_bytes()));
    let header = presented.authorization.and_then(|h| h.strip_prefix("Bearer ")).map(str::trim);
    let cookie = presented.cookie.and_then(|c| c.split(';').map(str::trim).find_map(|kv| kv.strip_prefix(COOKIE).and_then(|v| v.strip_prefix('='))));
    // Every place is compared (no early return), so the time does not say which one matched.
    let found = [header, query_token(presented.query), cookie].into_iter().flatten().fold(false, |any, given| matches(given) | any);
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
        let auth = format!("Bearer {t}");
        let query = format!("a=1&token={t}");
        let cookie = format!("x=1; {COOKIE}={t}");
        assert!(allows(&t, &Presented { authorization: Some(&auth), ..Default::default() }));
        assert!(allows(&t, &Presented { query: Some(&query), ..Default::default() }));
        assert!(allows(&t, &Presented { cookie: Some(&cookie), ..Default::default() }));
        assert!(!allows(&t, &Presented::default()));
        // The same but for its last digit (a token that ends in 0 gets a 1).
        let almost = format!("{}{}", &t[..47], if t.ends_with('0') { '1' } else { '0' });
        let wrong = format!("Bearer {almost}");
        assert!(!allows(&t, &Presented { authorization: Some(&wrong), query: Some("token="), cookie: Some("synseek_token_x=1") }));
        assert!(!allows(&t, &Presented { authorization: Some(&t), ..Default::default() }), "without `Bearer `");
    }

    #[test]
    fn a_short_or_unsafe_token_is_refused() {
        assert!(check_token("0123456789abcdef").is_ok());
        assert!(check_token("short").is_err());
        assert!(check_token("0123456789abcdef&x").is_err());
    }
}
